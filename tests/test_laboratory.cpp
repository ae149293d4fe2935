// Laboratory tests of Sections 3.1, 3.2 and 4.4 on a small bonded specimen: membrane resultant,
// hydrostatic confinement, triaxial and direct tension.
#include "dem/bonded_specimen.hpp"
#include "dem/laboratory_test.hpp"
#include "small_specimen.hpp"
#include "dem/membrane.hpp"
#include "dem/packing.hpp"
#include "verification/elastic_probe.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cstdio>

using namespace dem;
using test_support::small_specimen;

namespace {

const Particles& packing() { return test_support::small_packing(); }

// The default 2500-sphere specimen, for statistics that 300 spheres cannot give.
const Particles& default_packing() {
  static const Particles s = random_packing(Parameters{});
  return s;
}

}  // namespace

// Eq. 6 sphere by sphere: F_i = pi R_i^2 A_b / (sum_j pi R_j^2) p, radial and inward, at the centre.
TEST(Membrane, EachBoundarySphereCarriesItsEq6ForceRadiallyInward) {
  const Parameters p = small_specimen();
  auto sim = make_bonded_simulation(packing(), p);
  const double area = 2.0 * pi * 4e-3 * 16e-3, pressure = 10e6;
  auto m = std::make_shared<Membrane>(pressure, area, 50, false);
  Particles& s = sim->particles();
  for (auto& f : s.force) f.setZero();
  m->apply(*sim);
  ASSERT_GT(m->boundary().size(), 50u);
  double projected = 0.0;
  for (const std::int32_t i : m->boundary()) projected += pi * s.radius[i] * s.radius[i];
  std::vector<char> on(s.size(), 0);
  for (const std::int32_t i : m->boundary()) {
    on[i] = 1;
    const Vec3& x = s.position[i];
    const double rho = std::hypot(x.x(), x.y());
    const double f = pi * s.radius[i] * s.radius[i] * area / projected * pressure;
    const Vec3 expected(-f * x.x() / rho, -f * x.y() / rho, 0.0);
    EXPECT_LT((s.force[i] - expected).norm(), 1e-12 * f) << "sphere " << i;
    // Every boundary sphere is near the lateral surface.
    EXPECT_GT(rho + s.radius[i], 4e-3 - 4.0 * 0.7e-3);
  }
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!on[i]) {
      EXPECT_EQ(s.force[i].norm(), 0.0) << "interior sphere " << i;
    }
  EXPECT_LT(std::abs(m->axial_torque()), 1e-12 * pressure * area * 4e-3);  // radial forces: no torque
  // Radial forces nearly balance over the whole surface; the rest is the packing's asymmetry.
  EXPECT_LT(m->net_force().norm(), 0.05 * m->force_magnitude_sum());
}

TEST(Hydrostatic, ConfinementGivesEqualPrincipalStressesAndBalancedPlatens) {
  Parameters p;
  p.test.type = TestKind::hydrostatic;
  p.test.confining_pressure = 10e6;
  auto sim = make_bonded_simulation(default_packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  EXPECT_EQ(r.stop_reason, "confined");
  const HistoryRow& last = r.history.back();
  EXPECT_NEAR(last.stress_top / 10e6, 1.0, 0.01);  // the 1% platen balance that ends the stage
  EXPECT_NEAR(last.stress_bottom / 10e6, 1.0, 0.01);
  EXPECT_GT(last.volumetric_strain, 0.0);
  // Average stress of the inner spheres, two diameters clear of the membrane (whose forces act at
  // the sphere centres) and of the platens: principal values equal within 10%.
  const Particles& s = sim->particles();
  std::vector<char> inner(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i)
    inner[i] = std::hypot(s.position[i].x(), s.position[i].y()) < 5.2e-3 && std::abs(s.position[i].z() - 16e-3) < 13e-3;
  const Eigen::Matrix3d sigma = average_stress(*sim, inner, 1.0);
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sigma).eigenvalues();
  EXPECT_LT(ev.maxCoeff(), 0.0);  // all compressive
  EXPECT_NEAR(ev.maxCoeff() / ev.minCoeff(), 1.0, 0.10) << "principal stresses " << ev.transpose();
}

TEST(Hydrostatic, ServoControlledLateralWallHoldsThePressure) {
  Parameters p = small_specimen();
  p.test.type = TestKind::hydrostatic;
  p.test.confining_pressure = 10e6;
  p.test.lateral_boundary = LateralBoundaryKind::servo_wall;
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  EXPECT_EQ(r.stop_reason, "confined");
  EXPECT_EQ(r.lateral.particles, 0u);
  const Wall& wall = sim->walls().back();
  ASSERT_EQ(wall.shape, WallShape::cylinder);
  const double h = sim->walls()[1].point.z() - sim->walls()[0].point.z();
  const double wall_stress = wall.normal_force_sum / (2.0 * pi * wall.radius * h);
  EXPECT_NEAR(wall_stress / 10e6, 1.0, 0.02);
  const HistoryRow& last = r.history.back();
  EXPECT_NEAR(last.stress_top / 10e6, 1.0, 0.01);
  EXPECT_NEAR(last.stress_bottom / 10e6, 1.0, 0.01);
  EXPECT_GT(last.volumetric_strain, 0.0);
  EXPECT_LT(last.lateral_strain, 0.0);  // pushed in
  // The wall presses only: no net lateral force, no torque about the axis.
  EXPECT_LT(std::hypot(wall.force_on_wall.x(), wall.force_on_wall.y()), 0.05 * wall.normal_force_sum);
}

TEST(Incremental, EveryAcceptedIncrementHasBalancedPlatens) {
  // Section 3.2: an increment is accepted once the top and bottom platen stresses differ by less
  // than the tolerance; every history row is taken at an acceptance.
  Parameters p = small_specimen();
  p.test.loading = LoadingMode::incremental;
  p.test.max_strain = 2e-3;
  p.test.balance_tolerance = 0.01;
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  ASSERT_GT(r.axial.increments, 20);
  EXPECT_EQ(r.axial.unbalanced_increments, 0);
  int rows = 0;
  for (const HistoryRow& row : r.history) {
    if (row.stage != 1) continue;
    ++rows;
    const double mean = 0.5 * (row.stress_top + row.stress_bottom);
    EXPECT_LT(std::abs(row.stress_top - row.stress_bottom), 0.01 * std::abs(mean)) << "step " << row.step;
  }
  EXPECT_EQ(rows, r.axial.increments);
  // Incremental loading holds each increment to balance: its slope is the equilibrium response,
  // the probe's increment between equilibria at 1e-3 and 2e-3 (past this specimen's seating).
  const verification::ElasticProbeResult probe = verification::elastic_compression(packing(), p);
  std::printf("incremental gauge E %.4g GPa nu %.4f, probe gauge E %.4g GPa nu %.4f\n", r.axial.macro.gauge.E_average * 1e-9,
              r.axial.macro.gauge.nu_average, probe.gauge.E * 1e-9, probe.gauge.nu);
  EXPECT_NEAR(r.axial.macro.gauge.E_average / probe.gauge.E, 1.0, 0.03);
  EXPECT_NEAR(r.axial.macro.gauge.nu_average, probe.gauge.nu, 0.03);
}

TEST(Triaxial, ConfinementRaisesStrength) {
  Parameters p = small_specimen();
  auto a = make_bonded_simulation(packing(), p);
  const TestResult ru = run_laboratory_test(*a, p);
  p.test.type = TestKind::triaxial;
  p.test.confining_pressure = 20e6;
  auto b = make_bonded_simulation(packing(), p);
  const TestResult rt = run_laboratory_test(*b, p);
  EXPECT_GT(rt.confinement.steps, 0);
  EXPECT_GT(rt.axial.peak_deviator, ru.axial.macro.peak_stress);  // pressure-dependent strength (Fig. 11)
  // Sec. 4.2, Fig. 12: "all curves have the same slope (Young's modulus)": the bonds are linear
  // springs, so confinement does not change the elastic response (internal gauge, no seating).
  // Compared at one deviator level, 10-30 MPa, below the first failures of either test.
  const double eu = test_support::gauge_modulus_between(ru, 10e6, 30e6);
  const double et = test_support::gauge_modulus_between(rt, 10e6, 30e6);
  std::printf("gauge E at 10-30 MPa: uniaxial %.4g GPa, triaxial 20 MPa %.4g GPa (40-60%% of peak: %.4g, %.4g)\n",
              eu * 1e-9, et * 1e-9, ru.axial.macro.gauge.E_average * 1e-9, rt.axial.macro.gauge.E_average * 1e-9);
  EXPECT_NEAR(et / eu, 1.0, 0.05);
  EXPECT_GT(rt.lateral.gained + rt.lateral.lost, 0);  // the boundary set follows the bulging
}

TEST(Tension, GluedPlatensFailTheSpecimenByTensileBreaks) {
  Parameters p = small_specimen();
  p.test.type = TestKind::tension;
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  EXPECT_EQ(r.stop_reason, "post_peak");
  // Eq. 1 is the same spring in tension and compression: before failure the gauge modulus in
  // tension is the one in compression, here against compression of the same specimen between the
  // same glued platens (only separated pairs that touch, in compression, and rotations break the
  // symmetry).
  Parameters c = small_specimen();
  c.platens.interface = PlatenParameters::Interface::glued;
  auto sc = make_bonded_simulation(packing(), c);
  const TestResult rc = run_laboratory_test(*sc, c);
  // Compared at one stress level, 4-12 MPa (half the tensile strength at most).
  const double et = test_support::gauge_modulus_between(r, 4e6, 12e6);
  const double ec = test_support::gauge_modulus_between(rc, 4e6, 12e6);
  std::printf("gauge E at 4-12 MPa: tension %.4g GPa, compression %.4g GPa; tensile strength %.4g MPa\n", et * 1e-9,
              ec * 1e-9, r.axial.tensile_strength * 1e-6);
  EXPECT_NEAR(et / ec, 1.0, 0.05);
  EXPECT_GT(sim->n_failures(FailureMode::tensile), 10 * std::max<std::int64_t>(1, sim->n_failures(FailureMode::shear)));
}

TEST(Triaxial, ServoWallKeepsTheConfinementDuringAxialLoading) {
  Parameters p = small_specimen();
  p.test.type = TestKind::triaxial;
  p.test.confining_pressure = 20e6;
  p.test.lateral_boundary = LateralBoundaryKind::servo_wall;
  p.test.max_strain = 3e-3;
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  // The servo wall holds the same lateral stress as the membrane: the elastic response under the
  // deviator is the same (gauge E), the boundary differs only in how it lets the surface move.
  Parameters q = p;
  q.test.lateral_boundary = LateralBoundaryKind::membrane;
  auto sm = make_bonded_simulation(packing(), q);
  const TestResult rm = run_laboratory_test(*sm, q);
  const double ew = test_support::gauge_modulus_between(r, 10e6, 30e6);
  const double em = test_support::gauge_modulus_between(rm, 10e6, 30e6);
  std::printf("gauge E at 10-30 MPa: servo wall %.4g GPa, membrane %.4g GPa (40-60%% of peak: %.4g, %.4g)\n", ew * 1e-9,
              em * 1e-9, r.axial.macro.gauge.E_average * 1e-9, rm.axial.macro.gauge.E_average * 1e-9);
  EXPECT_NEAR(ew / em, 1.0, 0.05);
  const Wall& wall = sim->walls().back();
  const double h = sim->walls()[1].point.z() - sim->walls()[0].point.z();
  EXPECT_NEAR(wall.normal_force_sum / (2.0 * pi * wall.radius * h) / 20e6, 1.0, 0.05);
  EXPECT_GT(wall.radius, 4e-3);  // the specimen dilates under the deviator
}

namespace {

// The Brazilian disc of the tests: 400 spheres, D = 12 mm, t = 6 mm (as the small specimen's).
Parameters brazilian_disc() {
  Parameters p = small_specimen();
  p.specimen.particles = 400;
  p.specimen.diameter = 12e-3;
  p.specimen.height = 6e-3;
  p.test.type = TestKind::brazilian;
  return p;
}
const Particles& disc_packing() {
  static const Particles s = random_packing(brazilian_disc());
  return s;
}

// Hondros' (plane) solution for a disc of radius R, thickness t, under two opposite point loads P
// along z: the in-plane stresses (tension positive) at (x, z), per 2 P / (pi t). Exact for the
// thickness-averaged stresses of a disc of any thickness (generalised plane stress; independent of
// the elastic constants).
Eigen::Vector2d hondros_sxx_szz(double x, double z, double radius) {
  const double r1 = x * x + (radius - z) * (radius - z), r2 = x * x + (radius + z) * (radius + z);
  const double d = 2.0 * radius;
  const double sxx = -(x * x * (radius - z) / (r1 * r1) + x * x * (radius + z) / (r2 * r2) - 1.0 / d);
  const double szz = -(std::pow(radius - z, 3) / (r1 * r1) + std::pow(radius + z, 3) / (r2 * r2) - 1.0 / d);
  return {sxx, szz};
}

}  // namespace

// The Brazilian test below its peak: the platen stress column is 2 P / (pi D t); the average stress
// (per-sphere Love formula, branch from each sphere's centre to its contact points) over the spheres
// whose centres lie within R / 2 of the disc's axis agrees with Hondros' field averaged over that
// circle, sigma_xx tensile and sigma_zz compressive; the first cracks lie on the loaded diameter.
TEST(Laboratory, BrazilianDiscCentreCarriesHondrosStress) {
  Parameters p = brazilian_disc();
  p.test.max_strain = 1.2e-3;  // about 40% of the peak (9.96 MPa at 2.0e-3 on this disc)
  auto sim = make_bonded_simulation(disc_packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  const double radius = 6e-3, t = 6e-3;
  EXPECT_DOUBLE_EQ(r.area0, 0.5 * pi * 2.0 * radius * t);
  const Wall& top = sim->walls()[1];
  const Wall& bottom = sim->walls()[0];
  const double force = 0.5 * (top.force_on_wall.z() - bottom.force_on_wall.z());  // P, mean of the platens
  const HistoryRow& last = r.history.back();
  EXPECT_NEAR(0.5 * (last.stress_top + last.stress_bottom), force / r.area0, 1e-9 * force / r.area0);
  // The disc's axis is y, its centre at x = z = 0.
  const Particles& s = sim->particles();
  const ContactList& c = sim->contacts();
  const double a = 0.5 * radius;
  std::vector<char> inside(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    inside[i] = std::hypot(s.position[i].x(), s.position[i].z()) < a;
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.state[k] == BondState::separated) continue;
    const Vec3 point = s.position[c.a[k]] + c.arm_a(k) * c.normal[k];
    if (inside[c.a[k]]) sigma += (point - s.position[c.a[k]]) * (-c.force_on_b[k]).transpose();
    if (inside[c.b[k]]) sigma += (point - s.position[c.b[k]]) * c.force_on_b[k].transpose();
  }
  sigma /= pi * a * a * t;
  // Hondros averaged over the circle of radius a (polar midpoint rule, converged to 1e-4).
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double weight = 0.0;
  const int nr = 200, nt = 400;
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nt; ++j) {
      const double rho = a * (i + 0.5) / nr, th = 2.0 * pi * (j + 0.5) / nt;
      mean += rho * hondros_sxx_szz(rho * std::cos(th), rho * std::sin(th), radius);
      weight += rho;
    }
  mean *= 2.0 * force / (pi * t) / weight;
  std::printf("P %.1f N, sigma_t %.3f MPa; centre circle: DEM sxx %.3f szz %.3f MPa, Hondros %.3f %.3f MPa\n", force,
              force / r.area0 * 1e-6, sigma(0, 0) * 1e-6, sigma(2, 2) * 1e-6, mean.x() * 1e-6, mean.y() * 1e-6);
  EXPECT_GT(sigma(0, 0), 0.0);
  EXPECT_NEAR(sigma(0, 0), mean.x(), 0.15 * std::abs(mean.x()));  // 0.2% on this packing (~100 spheres)
  EXPECT_NEAR(sigma(2, 2), mean.y(), 0.15 * std::abs(mean.y()));  // 7%
}

// To the peak: the Brazilian tensile strength is the peak of 2 P / (pi D t); the bonds break in
// tension and on the loaded diameter (|x| < R / 4 for most of them: a uniform spread over the disc
// would put 31% there). On this coarse disc between flat platens they start under the platens, not
// at the centre (a finding reported in the README).
TEST(Laboratory, BrazilianDiscSplitsAlongTheLoadedDiameter) {
  Parameters p = brazilian_disc();
  p.test.max_strain = 0.02;
  auto sim = make_bonded_simulation(disc_packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  double peak = 0.0;
  std::int64_t peak_step = 0;
  for (const HistoryRow& row : r.history)
    if (0.5 * (row.stress_top + row.stress_bottom) > peak) {
      peak = 0.5 * (row.stress_top + row.stress_bottom);
      peak_step = row.step;
    }
  EXPECT_DOUBLE_EQ(r.axial.tensile_strength, peak);
  EXPECT_EQ(r.stop_reason, "post_peak");
  EXPECT_EQ(r.axial.peak_deviator, 0.0);
  int on_diameter = 0, before_peak = 0, central = 0;
  for (const FailureEvent& e : sim->failures()) {
    if (e.step > peak_step) break;
    EXPECT_EQ(e.mode, FailureMode::tensile);
    ++before_peak;
    if (std::abs(e.position.x()) < 0.25 * 6e-3) ++on_diameter;
    if (std::abs(e.position.z()) < 0.5 * 6e-3) ++central;
  }
  std::printf("Brazilian strength %.3f MPa; %d bonds broken to the peak, %d on the loaded diameter, %d in |z| < R/2\n",
              r.axial.tensile_strength * 1e-6, before_peak, on_diameter, central);
  ASSERT_GE(before_peak, 5);
  EXPECT_GT(on_diameter, 0.7 * before_peak);
}

// dem/post_peak_stop.hpp on the case that found it (issue 13, stop 26): the measured-data loop's
// fitted base of blind case 11 on the 300-sphere specimen (E_c 126.7 GPa, T 14.65 MPa, c 183.8
// MPa, lambda 1.3, phi 68 deg), realizations with the strengths x (1 + k 1e-4). A burst at ~9 MPa
// and 0.08% strain dips to 70% of that early maximum and recovers; stopping at the first row below
// it (span 0, the rule before) ends most realizations there, loaded on they peak at 32-39 MPa.
// With a span of 2e-4 every realization reaches its true peak.
TEST(Uniaxial, AnEarlyBurstOfAWeakSpecimenDoesNotEndTheTest) {
  int early = 0;
  for (int k = 1; k <= 4; ++k) {
    Parameters p = small_specimen();
    p.contact.E_c = 126.65243203568838e9;
    p.contact.interaction_range = 1.3;
    p.contact.friction_angle = 68.0 * M_PI / 180.0;
    p.contact.ks_kn = 0.085;
    p.contact.tensile_strength = 14.650967834189819e6 * (1.0 + 1e-4 * k);
    p.contact.cohesion = 183.77968423588982e6 * (1.0 + 1e-4 * k);
    p.test.max_strain = 0.006;
    for (const double span : {0.0, 2e-4}) {
      Parameters q = p;
      q.test.stop_strain_span = span;
      auto sim = make_bonded_simulation(packing(), q);
      const TestResult r = run_laboratory_test(*sim, q);
      std::printf("k %d, span %.1e: peak %.2f MPa at strain %.5f (%s)\n", k, span, r.axial.macro.peak_stress * 1e-6,
                  r.axial.macro.strain_at_peak, r.stop_reason.c_str());
      if (span == 0.0) {
        early += r.axial.macro.peak_stress < 15e6;
      } else {
        EXPECT_EQ(r.stop_reason, "post_peak");
        EXPECT_GT(r.axial.macro.peak_stress, 25e6) << "realization " << k << " stopped before its peak";
        EXPECT_GT(r.axial.macro.strain_at_peak, 0.0015);
      }
    }
  }
  // If none of the four stops early with span 0, this specimen no longer shows the burst (the
  // engine's arithmetic changed the realizations): the test then checks nothing, so it says so.
  EXPECT_GT(early, 0) << "no realization shows the early burst any more: choose another case";
}
