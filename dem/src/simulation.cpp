#include "dem/simulation.hpp"

#include "dem/contact_kernel.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace dem {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
inline double sign(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

// Cundall's local (non-viscous) damping: each component of the unbalanced force is reduced by
// alpha |F| against the direction of motion. It removes kinetic energy without changing the static
// equilibrium, the usual choice for quasi-static DEM.
inline Vec3 local_damping(const Vec3& f, const Vec3& v, double alpha) {
  return Vec3(f.x() - alpha * std::abs(f.x()) * sign(v.x()),
              f.y() - alpha * std::abs(f.y()) * sign(v.y()),
              f.z() - alpha * std::abs(f.z()) * sign(v.z()));
}
}  // namespace

Simulation::Simulation(Particles particles, ContactList contacts, const Parameters& parameters)
    : parameters_(parameters), particles_(std::move(particles)), contacts_(std::move(contacts)) {
  if (particles_.size() == 0) throw std::invalid_argument("simulation needs at least one particle");
  r_min_ = *std::min_element(particles_.radius.begin(), particles_.radius.end());
  skin_ = verlet_skin(particles_.radius);
  find_bond_moments();
  refresh_neighbours();
  update_time_step();
}

std::size_t Simulation::add_wall(Wall w) {
  if (!w.fits(particles_.size())) w.reset_history();  // (a wall glued to this specimen keeps its glue)
  w.find_candidates(particles_, skin_);
  walls_.push_back(std::move(w));
  return walls_.size() - 1;
}

void Simulation::translate_wall(std::size_t w, const Vec3& d) {
  walls_[w].point += d;
  wall_travel_ += d.norm();
}

void Simulation::refresh_neighbours() {
  const auto t0 = Clock::now();
  const ContactParameters& cp = parameters_.contact;
  const std::vector<PairIndex> pairs =
      find_pairs(particles_.position, particles_.radius, new_contact_distance_factor(cp), skin_);
  merge_neighbours(contacts_, pairs, cp, particles_);
  for (Wall& w : walls_) w.find_candidates(particles_, skin_);
  build_adjacency();
  position_at_rebuild_ = particles_.position;
  max_displacement2_ = 0.0;
  wall_travel_ = 0.0;
  ++n_rebuilds_;
  timers_.neighbour_s += seconds(t0, Clock::now());
}

void Simulation::find_bond_moments() {
  const ContactList& c = contacts_;
  bond_moments_ = false;
  for (std::size_t k = 0; c.bond_moment_springs && k < c.size() && !bond_moments_; ++k)
    bond_moments_ = c.bending_stiffness[k] > 0.0 || c.twisting_stiffness[k] > 0.0;
  rolling_ = c.bond_moment_springs && c.rolling_resistance();
}

void Simulation::build_adjacency() {
  const std::size_t n = particles_.size();
  adjacency_start_.assign(n + 1, 0);
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    ++adjacency_start_[contacts_.a[k] + 1];
    ++adjacency_start_[contacts_.b[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) adjacency_start_[i + 1] += adjacency_start_[i];
  adjacency_.resize(adjacency_start_[n]);
  std::vector<std::int32_t> fill(adjacency_start_.begin(), adjacency_start_.end() - 1);
  // Contacts are sorted by (a, b), so every sphere's entries come out in increasing contact order:
  // the gather sums in the same order whatever the number of threads.
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    adjacency_[fill[contacts_.a[k]]++] = static_cast<std::int32_t>(2 * k);
    adjacency_[fill[contacts_.b[k]]++] = static_cast<std::int32_t>(2 * k + 1);
  }
}

double Simulation::critical_time_step() const {
  const Particles& s = particles_;
  const ContactList& c = contacts_;
  const std::size_t n = s.size();
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  for (std::size_t k = 0; k < c.size(); ++k) {
    const int i = c.a[k], j = c.b[k];
    const double arm_i = c.equilibrium_distance[k] * s.radius[i] / (s.radius[i] + s.radius[j]);
    const double arm_j = c.equilibrium_distance[k] - arm_i;
    const double gi = std::sqrt(s.mass[i] / s.inertia[i]), gj = std::sqrt(s.mass[j] / s.inertia[j]);
    // Gershgorin row sums of the mass-scaled stiffness matrix, counting the coupling of the shear
    // spring to both spheres' translation and rotation.
    kt[i] += c.kn(k) + c.ks(k) * (1.0 + arm_i * gi);
    kt[j] += c.kn(k) + c.ks(k) * (1.0 + arm_j * gj);
    kr[i] += c.ks(k) * (arm_i * arm_i + arm_i / gi);
    kr[j] += c.ks(k) * (arm_j * arm_j + arm_j / gj);
    if (bond_moments_) {  // the rotational springs couple the two spheres' rotations only
      kr[i] += c.bending_stiffness[k] + c.twisting_stiffness[k];
      kr[j] += c.bending_stiffness[k] + c.twisting_stiffness[k];
    }
    if (rolling_) {  // every pair of the list may touch and roll before the next update
      const double k_roll = rolling_stiffness(k);
      kr[i] += k_roll;
      kr[j] += k_roll;
    }
  }
  for (const Wall& w : walls_) {
    for (const std::int32_t i : w.candidates) {
      const double kn = wall_normal_stiffness(w.E_c, s.radius[i]);
      kt[i] += kn * (1.0 + w.ks_kn * (1.0 + s.radius[i] * std::sqrt(s.mass[i] / s.inertia[i])));
      kr[i] += w.ks_kn * kn * s.radius[i] * s.radius[i];
    }
  }
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    // Central differences are stable for dt < 2 / omega_max, omega^2 <= 2 K / m (neighbour coupling).
    if (kt[i] > 0.0) dt = std::min(dt, 2.0 / std::sqrt(2.0 * kt[i] / s.mass[i]));
    if (kr[i] > 0.0) dt = std::min(dt, 2.0 / std::sqrt(2.0 * kr[i] / s.inertia[i]));
  }
  if (!std::isfinite(dt)) {  // no contact at all: bound the step by a free sphere's own spring
    const double kn = normal_stiffness(parameters_.contact.E_c, 2.0 * r_min_);
    const double m = *std::min_element(s.mass.begin(), s.mass.end());
    dt = 2.0 / std::sqrt(2.0 * kn / m);
  }
  return dt;
}

void Simulation::compute_contact_forces() {
  const Particles& s = particles_;
  ContactList& c = contacts_;
  const double dt = dt_;
  const double tan_phi_r = c.tan_phi_residual;  // the list's, from the parameters of its last rebuild
  const ContactParameters& cp = parameters_.contact;
  const double beta_n = cp.damping_normal, beta_s = cp.damping_shear;
  const bool dashpots = beta_n > 0.0 || beta_s > 0.0;
  const std::int64_t nc = static_cast<std::int64_t>(c.size());
  const double overlap_limit = parameters_.integration.overlap_limit;
  bool failed = false, overlapped = false;

  // Contacts go in blocks whose bounds do not depend on the thread count, so each contact takes
  // the same path however many threads run. In a block, the fast path first (contact_kernel.hpp),
  // then the full law (contact_law.hpp) for every contact the fast path left, while the block is
  // still in cache: one parallel pass over the contacts, one fork and join.
  const bool kernel = contact_kernel_ && !dashpots;
  const bool moments = bond_moments_, rolling = rolling_;
  ContactKernelSettings fast;
  fast.bond_moments = moments;
  fast.dt = dt;
  fast.overlap_limit = overlap_limit;
  fast.release_factor = new_contact_distance_factor(cp);
  fast.broken_contacts = !rolling;  // a broken contact's rolling moment is the full law's
  const double mu_r = c.rolling_friction;
  if (kernel && needs_full_law_.size() != c.size()) needs_full_law_.resize(c.size());  // when the list changes
  std::uint8_t* flags = needs_full_law_.data();
  constexpr std::int64_t block = 256;
  const std::int64_t n_blocks = (nc + block - 1) / block;
  int team = 1;
  // Each thread takes one contiguous run of blocks, sized by its measured speed (work_split.hpp).
#pragma omp parallel reduction(|| : failed, overlapped)
  {
    const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
    if (thread == 0) team = threads;
    const double started = omp_get_wtime();
    const auto [blk0, blk1] = contact_split_.range(thread, threads, n_blocks);
    for (std::int64_t blk = blk0; blk < blk1; ++blk) {
      const std::int64_t k0 = blk * block, k1 = std::min(nc, k0 + block);
      if (kernel) overlapped = contact_kernel_forces(s, c, k0, k1, fast, flags) || overlapped;
      for (std::int64_t k = k0; k < k1; ++k) {
        if (kernel && !flags[k]) continue;
        const int ia = c.a[k], ib = c.b[k];
        const Vec3 ab = s.position[ib] - s.position[ia];
        const double d2 = ab.squaredNorm();
        if (c.state[k] == BondState::separated && d2 >= c.equilibrium_distance[k] * c.equilibrium_distance[k]) {
          c.force_on_b[k].setZero();
          c.moment_direction[k].setZero();
          c.failure[k] = FailureMode::none;  // (a separated pair's F_n is zero whatever its distance)
          continue;
        }
        const PairGeometry g = pair_geometry(s.position[ia], s.position[ib], c.point_fraction[k]);
        const Vec3 &va = s.velocity[ia], &vb = s.velocity[ib];
        const Vec3 &wa = s.angular_velocity[ia], &wb = s.angular_velocity[ib];
        if (c.state[k] != BondState::separated)
          advance_shear_displacement(c.shear_displacement[k], c.normal[k], g.normal, g.arm_a, g.arm_b, va, vb, wa, wb, dt);
        BondRimLoad rim;
        if (moments && c.state[k] == BondState::bonded)
          rim = advance_bond_moment(c.bond_moment[k], c.normal[k], g.normal, wa, wb, dt, c.bending_stiffness[k],
                                    c.twisting_stiffness[k], c.rim_moment_factor[k]);
        // A contact that enters the step unbonded rolls against its rolling spring (a bond that fails
        // in this step starts from the zero moment its failure leaves, at the next step).
        const bool rolls = rolling && c.state[k] != BondState::bonded;
        const double r_roll = rolls ? rolling_radius(s.radius[ia], s.radius[ib]) : 0.0;
        if (rolls)
          advance_rolling_moment(c.bond_moment[k], c.normal[k], g.normal, wa, wb, dt,
                                 dem::rolling_stiffness(c.rolling_stiffness_factor, c.ks(k), r_roll));
        c.normal[k] = g.normal;
        double cn = 0.0, cs = 0.0;
        Vec3 v_rel = Vec3::Zero();
        if (dashpots) {
          const double m_eff = s.mass[ia] * s.mass[ib] / (s.mass[ia] + s.mass[ib]);
          cn = 2.0 * beta_n * std::sqrt(m_eff * c.kn(k));
          cs = 2.0 * beta_s * std::sqrt(m_eff * c.ks(k));
          v_rel = contact_relative_velocity(g.normal, g.arm_a, g.arm_b, va, vb, wa, wb);
        }
        // Only unbonded contacts can be released; bonds need neither distance.
        ReleasedContact released{0.0, 0.0, 0.0};
        double release = 0.0;
        if (c.state[k] != BondState::bonded) {
          released = released_contact(cp, s.radius[ia], s.radius[ib]);
          release = std::max(c.equilibrium_distance[k], released.equilibrium_distance);
        }
        Vec3 no_bond_moment = Vec3::Zero();  // a list without the bond-moment fields
        // K_n, K_s, tan(phi) as the list derives them; what the law writes to them on a release or a
        // failure follows again from the new D_eq and state (ContactList), so it is not kept.
        double kn = c.kn(k), ks = c.ks(k), tan_phi = c.tan_phi(k);
        const ContactForce f = apply_contact_law(
            ContactStateRef{c.state[k], c.shear_displacement[k], c.equilibrium_distance[k], c.cohesion_force[k],
                            tan_phi, kn, ks, c.tensile_force_limit[k],
                            c.bond_moment_springs ? c.bond_moment[k] : no_bond_moment},
            g, tan_phi_r, released, release, cn, cs, v_rel, rim);
        if (rolls) slip_rolling_moment(c.bond_moment[k], mu_r * r_roll * f.normal_force);
        c.force_on_b[k] = f.force_on_b;
        c.moment_direction[k] = g.normal.cross(f.shear_force_on_a);
        c.distance[k] = g.distance;
        c.failure[k] = f.failure;
        failed = failed || f.failure != FailureMode::none;
        // (D_eq - d) / D_eq > limit, without a division in the loop
        overlapped = overlapped || f.normal_force > overlap_limit * c.kn(k) * c.equilibrium_distance[k];
      }
    }
    contact_split_.record(thread, omp_get_wtime() - started);
  }
  contact_split_.end_pass(team);
  overlap_exceeded_ = overlapped;
  any_failure_ = failed;
}

void Simulation::gather_forces() {
  Particles& s = particles_;
  const ContactList& c = contacts_;
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  // One contiguous run of spheres a thread, sized by its speed (work_split.hpp); the bond moments'
  // pass below takes the same runs.
#pragma omp parallel
  {
    const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
    const double started = omp_get_wtime();
    const auto [i0, i1] = sphere_split_.range(thread, threads, n);
    for (std::int64_t i = i0; i < i1; ++i) {
      Vec3 f = Vec3::Zero(), t = Vec3::Zero();
      for (std::int32_t e = adjacency_start_[i]; e < adjacency_start_[i + 1]; ++e) {
        const std::int32_t entry = adjacency_[e];
        const std::int32_t k = entry >> 1;
        if (entry & 1) {  // sphere is b
          f += c.force_on_b[k];
          t += c.arm_b(k) * c.moment_direction[k];  // Eq. 3: M_B = r_BC x F_s(B)
        } else {
          f -= c.force_on_b[k];
          t += c.arm_a(k) * c.moment_direction[k];  // Eq. 3: M_A = r_AC x F_s(A)
        }
      }
      s.force[i] = f;
      s.torque[i] = t;
    }
    // The bond moments act on B and, reversed, on A (zero once a bond has failed), as the rolling
    // moments of unbonded contacts do.
    if (bond_moments_ || rolling_) {
      const bool rolling = rolling_;
      for (std::int64_t i = i0; i < i1; ++i) {
        Vec3 t = Vec3::Zero();
        for (std::int32_t e = adjacency_start_[i]; e < adjacency_start_[i + 1]; ++e) {
          const std::int32_t entry = adjacency_[e];
          const std::int32_t k = entry >> 1;
          if (!rolling && c.state[k] != BondState::bonded) continue;
          t += (entry & 1) ? c.bond_moment[k] : Vec3(-c.bond_moment[k]);
        }
        s.torque[i] += t;
      }
    }
    sphere_split_.record(thread, omp_get_wtime() - started);
  }
}

void Simulation::integrate() {
  Particles& s = particles_;
  const double dt = dt_;
  const double alpha = parameters_.integration.local_damping;
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  double max_disp2 = max_displacement2_, max_step2 = 0.0;
  bool bad = false;
  int team = 1;
#pragma omp parallel reduction(max : max_disp2, max_step2) reduction(|| : bad)
  {
    const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
    if (thread == 0) team = threads;
    const double started = omp_get_wtime();
    const auto [i0, i1] = sphere_split_.range(thread, threads, n);
    for (std::int64_t i = i0; i < i1; ++i) {
      if (!s.prescribed[i]) {
        Vec3 f = s.force[i], t = s.torque[i];
        if (alpha > 0.0) {
          f = local_damping(f, s.velocity[i], alpha);
          t = local_damping(t, s.angular_velocity[i], alpha);
        }
        s.velocity[i] += f * (dt / s.mass[i]);
        s.angular_velocity[i] += t * (dt / s.inertia[i]);
      }
      const Vec3 dx = s.velocity[i] * dt;
      s.position[i] += dx;
      max_step2 = std::max(max_step2, dx.squaredNorm());
      max_disp2 = std::max(max_disp2, (s.position[i] - position_at_rebuild_[i]).squaredNorm());
      bad = bad || !std::isfinite(s.position[i].x() + s.position[i].y() + s.position[i].z());
    }
    sphere_split_.record(thread, omp_get_wtime() - started);
  }
  sphere_split_.end_pass(team);
  max_displacement2_ = max_disp2;
  max_step_displacement2_ = max_step2;
  non_finite_ = bad;
  double travel = 0.0;
  for (Wall& w : walls_) {
    w.advance(dt);
    travel = std::max(travel, (w.shape == WallShape::plane ? w.velocity.norm() : std::abs(w.radial_velocity)) * dt);
  }
  wall_travel_ += travel;
}

void Simulation::log_failures() {
  if (!any_failure_) return;
  ContactList& c = contacts_;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const FailureMode m = c.failure[k];
    if (m == FailureMode::none) continue;
    const Vec3 point = particles_.position[c.a[k]] + c.arm_a(k) * c.normal[k];
    failures_.push_back({step_, time_, c.a[k], c.b[k], m, point});
    ++failure_counts_[static_cast<int>(m)];
    if (m == FailureMode::tensile || m == FailureMode::shear) {
      ++particles_.broken_bonds[c.a[k]];
      ++particles_.broken_bonds[c.b[k]];
    }
  }
}

void Simulation::check_stability() const {
  const double safety = parameters_.integration.timestep_safety;
  auto fail = [&](const std::string& what) {
    std::ostringstream os;
    os << "instability at step " << step_ << " (t = " << time_ << " s, dt = " << dt_ << " s): " << what
       << "; lower integration.timestep_safety (now " << safety
       << ") or raise integration.local_damping / contact damping";
    throw InstabilityError(os.str());
  };
  if (non_finite_) fail("a particle position became NaN or infinite");
  if (max_step_displacement2_ > 0.0025 * r_min_ * r_min_) {
    std::size_t worst = 0;
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (particles_.velocity[i].squaredNorm() > particles_.velocity[worst].squaredNorm()) worst = i;
    std::ostringstream os;
    os << "particle " << worst << " at (" << particles_.position[worst].transpose() << ") m moved "
       << particles_.velocity[worst].norm() * dt_
       << " m in one step, more than 5% of the smallest radius (runaway kinetic energy)";
    fail(os.str());
  }
  if (overlap_exceeded_) {
    std::ostringstream os;
    os << "a contact overlap reached " << max_contact_strain() << " of its equilibrium distance (limit "
       << parameters_.integration.overlap_limit << ", integration.overlap_limit)";
    fail(os.str());
  }
}

void Simulation::step() {
  const auto t0 = Clock::now();
  compute_contact_forces();
  gather_forces();
  const auto t1 = Clock::now();
  for (Wall& w : walls_) w.apply(particles_, dt_);
  for (auto& h : hooks_) h->apply(*this);
  integrate();
  log_failures();
  time_ += dt_;
  ++step_;
  check_stability();
  const auto t2 = Clock::now();
  timers_.force_s += seconds(t0, t1);
  timers_.integration_s += seconds(t1, t2);
  if (std::sqrt(max_displacement2_) + wall_travel_ > 0.5 * skin_) {
    refresh_neighbours();
    if (auto_time_step_) update_time_step();
  }
}

Energy Simulation::energy() const {
  Energy e;
  const Particles& s = particles_;
  for (std::size_t i = 0; i < s.size(); ++i) {
    e.translational += 0.5 * s.mass[i] * s.velocity[i].squaredNorm();
    e.rotational += 0.5 * s.inertia[i] * s.angular_velocity[i].squaredNorm();
  }
  const ContactList& c = contacts_;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.state[k] == BondState::separated) continue;
    const double fn = c.normal_force(k);
    if (c.state[k] != BondState::bonded && fn <= 0.0) continue;
    e.normal_spring += 0.5 * fn * fn / c.kn(k);
    e.shear_spring += 0.5 * c.ks(k) * c.shear_displacement[k].squaredNorm();
    if (bond_moments_ && c.state[k] == BondState::bonded) {
      const double twist = c.bond_moment[k].dot(c.normal[k]);
      const Vec3 bending = c.bond_moment[k] - twist * c.normal[k];
      if (c.bending_stiffness[k] > 0.0) e.bond_moment_spring += 0.5 * bending.squaredNorm() / c.bending_stiffness[k];
      if (c.twisting_stiffness[k] > 0.0) e.bond_moment_spring += 0.5 * twist * twist / c.twisting_stiffness[k];
    }
    if (rolling_ && c.state[k] != BondState::bonded) {
      const double k_roll = rolling_stiffness(k);
      if (k_roll > 0.0) e.rolling_spring += 0.5 * c.bond_moment[k].squaredNorm() / k_roll;  // (K_s/K_n = 0: no spring)
    }
  }
  for (const Wall& w : walls_) {
    for (const std::int32_t i : w.candidates) {
      Vec3 n;
      const double h = w.gap(s.position[i], n);
      const double kn = wall_normal_stiffness(w.E_c, s.radius[i]);
      const double glue_at = w.glue_distance_of(i);
      const double delta = glue_at > 0.0 ? glue_at - h : s.radius[i] - h;
      if (delta <= 0.0 && glue_at <= 0.0) continue;
      e.normal_spring += 0.5 * kn * delta * delta;
      if (!w.shear_displacement.empty()) e.shear_spring += 0.5 * w.ks_kn * kn * w.shear_displacement[i].squaredNorm();
    }
  }
  return e;
}

double Simulation::unbalanced_force_ratio() const {
  double sum_f = 0.0;
  std::size_t nf = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (particles_.prescribed[i]) continue;
    sum_f += particles_.force[i].norm();
    ++nf;
  }
  double sum_c = 0.0;
  std::size_t ncf = 0;
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    const double f = contacts_.force_on_b[k].norm();
    if (f > 0.0) {
      sum_c += f;
      ++ncf;
    }
  }
  if (ncf == 0 || nf == 0) return sum_f > 0.0 ? 1.0 : 0.0;
  return (sum_f / nf) / (sum_c / ncf);
}

double Simulation::max_contact_strain() const {
  double worst = 0.0;
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    const double fn = contacts_.normal_force(k);
    if (fn > 0.0) worst = std::max(worst, fn / (contacts_.kn(k) * contacts_.equilibrium_distance[k]));
  }
  return worst;
}

double Simulation::mean_coordination() const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < contacts_.size(); ++k)
    if (contacts_.state[k] == BondState::bonded || contacts_.normal_force(k) > 0.0) ++n;
  return 2.0 * static_cast<double>(n) / static_cast<double>(particles_.size());
}

}  // namespace dem
