#include "dem/intact_bond_kernel.hpp"

#include <bit>
#include <cmath>

namespace dem {
namespace {

// mask all ones: a, all zeros: b (exactly, bit for bit).
inline __attribute__((always_inline)) double select_bits(std::uint64_t mask, double a, double b) {
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & mask) | (std::bit_cast<std::uint64_t>(b) & ~mask));
}

}  // namespace

bool intact_bond_forces(const Particles& s, ContactList& c, std::int64_t k0, std::int64_t k1, double dt,
                        double overlap_limit, std::uint8_t* needs_full_law) {
  // Vec3 is three packed doubles, so the arrays of vectors are arrays of doubles with stride 3.
  const double* __restrict X = s.position.front().data();
  const double* __restrict V = s.velocity.front().data();
  const double* __restrict W = s.angular_velocity.front().data();
  const std::int32_t* __restrict A = c.a.data();
  const std::int32_t* __restrict B = c.b.data();
  const double* __restrict Deq = c.equilibrium_distance.data();
  const double* __restrict T = c.tensile_force_limit.data();
  const double* __restrict Coh = c.cohesion_force.data();
  // K_n, K_s and tan(phi) of an intact bond, as ContactList derives them.
  const double E_c = c.E_c, ks_kn = c.ks_kn, tan_phi = c.tan_phi_intact;
  const double* __restrict Pf = c.point_fraction.data();
  const BondState* __restrict State = c.state.data();
  double* __restrict Us = c.shear_displacement.front().data();
  double* __restrict Nrm = c.normal.front().data();
  double* __restrict F = c.force_on_b.front().data();
  double* __restrict M = c.moment_direction.front().data();
  double* __restrict Dist = c.distance.data();
  FailureMode* __restrict Fail = c.failure.data();
  // One contact's elastic step (ia, ib: 3 a, 3 b). Writes to `full_law` whether the full law must
  // take the contact over; returns whether it finished with an overlap past the limit.
  const auto contact = [&](std::int64_t k, std::int64_t ia, std::int64_t ib, bool is_bonded,
                           std::int64_t& full_law) __attribute__((always_inline)) -> std::int64_t {
    // pair_geometry
    const double abx = X[ib] - X[ia], aby = X[ib + 1] - X[ia + 1], abz = X[ib + 2] - X[ia + 2];
    const double d = std::sqrt(abx * abx + aby * aby + abz * abz);
    const double inv_d = 1.0 / d;
    const double nx = abx * inv_d, ny = aby * inv_d, nz = abz * inv_d;
    const double arm_a = d * Pf[k], arm_b = d - arm_a;
    // advance_shear_displacement: the mid-step normal (small-angle form)
    const double ox = Nrm[3 * k], oy = Nrm[3 * k + 1], oz = Nrm[3 * k + 2];
    const double ex = nx - ox, ey = ny - oy, ez = nz - oz;
    const double dn2 = ex * ex + ey * ey + ez * ez;
    const double h = 0.5 + 0.0625 * dn2;
    const double mx = h * (ox + nx), my = h * (oy + ny), mz = h * (oz + nz);
    // relative velocity at C on the mid-step plane: (vb - arm_b wb x m) - (va + arm_a wa x m)
    const double wax = W[ia], way = W[ia + 1], waz = W[ia + 2];
    const double wbx = W[ib], wby = W[ib + 1], wbz = W[ib + 2];
    const double rx = (V[ib] - arm_b * (wby * mz - wbz * my)) - (V[ia] + arm_a * (way * mz - waz * my));
    const double ry = (V[ib + 1] - arm_b * (wbz * mx - wbx * mz)) - (V[ia + 1] + arm_a * (waz * mx - wax * mz));
    const double rz = (V[ib + 2] - arm_b * (wbx * my - wby * mx)) - (V[ia + 2] + arm_a * (wax * my - way * mx));
    const double rm = mx * rx + my * ry + mz * rz;
    const double dux = (rx - mx * rm) * dt, duy = (ry - my * rm) * dt, duz = (rz - mz * rm) * dt;
    // carry_shear_displacement, small-angle forms: rotation n_old -> n ...
    const double ux0 = Us[3 * k], uy0 = Us[3 * k + 1], uz0 = Us[3 * k + 2];
    double ux = ux0, uy = uy0, uz = uz0;
    const double kx = oy * nz - oz * ny, ky = oz * nx - ox * nz, kz = ox * ny - oy * nx;
    const double cth = ox * nx + oy * ny + oz * nz;
    const double s2 = kx * kx + ky * ky + kz * kz;
    const double ku = (kx * ux + ky * uy + kz * uz) * (0.5 * (1.0 + 0.25 * s2));
    const double r1x = cth * ux + (ky * uz - kz * uy) + kx * ku;
    const double r1y = cth * uy + (kz * ux - kx * uz) + ky * ku;
    const double r1z = cth * uz + (kx * uy - ky * ux) + kz * ku;
    // ... then the twist about n by the mean spin
    const double twist = 0.5 * ((wax + wbx) * mx + (way + wby) * my + (waz + wbz) * mz) * dt;
    const double t2 = twist * twist;
    const double sn = twist * (1.0 - t2 / 6.0), co = 1.0 - 0.5 * t2;
    ux = co * r1x + sn * (ny * r1z - nz * r1y);
    uy = co * r1y + sn * (nz * r1x - nx * r1z);
    uz = co * r1z + sn * (nx * r1y - ny * r1x);
    const double un = nx * ux + ny * uy + nz * uz;
    ux -= nx * un;
    uy -= ny * un;
    uz -= nz * un;
    const double dun = nx * dux + ny * duy + nz * duz;
    ux += dux - nx * dun;
    uy += duy - ny * dun;
    uz += duz - nz * dun;
    // Eq. 1 and Eq. 2
    const double kn = normal_stiffness(E_c, Deq[k]), ks = ks_kn * kn;
    const double fn = kn * (Deq[k] - d);
    const double fsx = -ks * ux, fsy = -ks * uy, fsz = -ks * uz;
    // Eq. 4 and Eq. 5 as tests: a failure is the full law's to handle. Bitwise operators and
    // selects instead of branches keep the loop straight-line, which is what lets it vectorise.
    const double strength = Coh[k] + fn * tan_phi;
    const bool full = !is_bonded | (fn < -T[k]) | (strength < 0.0) |
                      (fsx * fsx + fsy * fsy + fsz * fsz > strength * strength) | !(dn2 < 1e-8) | !(s2 < 1e-8) |
                      !(std::abs(twist) < 1e-4);
    full_law = full;
    // The history (u_s, n) of a flagged contact stays as it was; its outputs are overwritten by
    // the full law.
    // The select is written on the bits: as `full ? old : new` the compiler makes it a masked
    // store, which it cannot do at stride 3, and the loop would not vectorise.
    const std::uint64_t keep = -static_cast<std::uint64_t>(full);
    Us[3 * k] = select_bits(keep, ux0, ux);
    Us[3 * k + 1] = select_bits(keep, uy0, uy);
    Us[3 * k + 2] = select_bits(keep, uz0, uz);
    Nrm[3 * k] = select_bits(keep, ox, nx);
    Nrm[3 * k + 1] = select_bits(keep, oy, ny);
    Nrm[3 * k + 2] = select_bits(keep, oz, nz);
    F[3 * k] = fn * nx + fsx;
    F[3 * k + 1] = fn * ny + fsy;
    F[3 * k + 2] = fn * nz + fsz;
    // n x (shear force on A) = n x (-fs)
    M[3 * k] = -(ny * fsz - nz * fsy);
    M[3 * k + 1] = -(nz * fsx - nx * fsz);
    M[3 * k + 2] = -(nx * fsy - ny * fsx);
    Dist[k] = d;
    return static_cast<std::int64_t>(!full & (fn > overlap_limit * kn * Deq[k]));
  };

  // Blocks of eight contacts whose vectorised body holds only 8-byte values: a one-byte or
  // four-byte value in it (state, flag, sphere index) would set the vectorisation factor to 64 or
  // 16 lanes, several registers for every double of the body, and the loop would spend its time
  // spilling them (issue 14). The narrow fields are widened before the body and narrowed after.
  std::int64_t overlapped = 0;
  constexpr std::int64_t lanes = 8;
  std::int64_t k = k0;
  for (; k + lanes <= k1; k += lanes) {
    std::int64_t ia[lanes], ib[lanes], is_bonded[lanes], full_law[lanes];
    for (std::int64_t j = 0; j < lanes; ++j) {
      ia[j] = 3 * static_cast<std::int64_t>(A[k + j]);
      ib[j] = 3 * static_cast<std::int64_t>(B[k + j]);
      is_bonded[j] = State[k + j] == BondState::bonded;
    }
#pragma omp simd reduction(| : overlapped)
    for (std::int64_t j = 0; j < lanes; ++j)
      overlapped |= contact(k + j, ia[j], ib[j], is_bonded[j] != 0, full_law[j]);
    for (std::int64_t j = 0; j < lanes; ++j) {
      needs_full_law[k + j] = static_cast<std::uint8_t>(full_law[j]);
      Fail[k + j] = FailureMode::none;
    }
  }
  for (; k < k1; ++k) {
    std::int64_t full_law;
    overlapped |= contact(k, 3 * static_cast<std::int64_t>(A[k]), 3 * static_cast<std::int64_t>(B[k]),
                          State[k] == BondState::bonded, full_law);
    needs_full_law[k] = static_cast<std::uint8_t>(full_law);
    Fail[k] = FailureMode::none;
  }
  return overlapped != 0;
}

}  // namespace dem
