// The effect catalogue (dem/effects.hpp): each effect off by default, its keys checked by the input,
// and its laboratory signature against a number on the small specimen.
#include "small_specimen.hpp"

#include "dem/bonded_specimen.hpp"
#include "dem/effects.hpp"
#include "dem/input.hpp"
#include "dem/laboratory_test.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

using namespace dem;

namespace {

const Particles& packing() { return test_support::small_packing(); }

// Least-squares slope of the mean platen stress against `strain` (the ram/platen strain or the
// internal gauge) over the axial rows with stress in [lo, hi] Pa, on the first rise.
double modulus_between(const TestResult& r, double lo, double hi, bool gauge) {
  std::vector<double> e, s;
  for (const HistoryRow& row : r.history) {
    if (row.stage != 1) continue;
    const double stress = 0.5 * (row.stress_top + row.stress_bottom) - row.confining_pressure;
    if (stress > hi) break;
    if (stress >= lo) {
      e.push_back(gauge ? row.gauge_axial_strain : row.axial_strain);
      s.push_back(stress);
    }
  }
  return least_squares_slope(e, s);
}

// The ram (platen) strain, or the internal gauge's, at which the mean platen stress first reaches
// `level` (Pa), interpolated between history rows.
double strain_at(const TestResult& r, double level, bool gauge = false) {
  double s_prev = 0.0, e_prev = 0.0;
  for (const HistoryRow& row : r.history) {
    if (row.stage != 1) continue;
    const double stress = 0.5 * (row.stress_top + row.stress_bottom);
    const double e = gauge ? row.gauge_axial_strain : row.axial_strain;
    if (stress >= level) return e_prev + (e - e_prev) * (level - s_prev) / (stress - s_prev);
    s_prev = stress;
    e_prev = e;
  }
  return std::nan("");
}

TestResult uniaxial(Parameters p, double max_strain) {
  p.test.type = TestKind::uniaxial;
  p.test.max_strain = max_strain;
  auto sim = make_bonded_simulation(packing(), p);
  return run_laboratory_test(*sim, p);
}

}  // namespace

TEST(Effects, DefaultsSwitchNoEffectOnAndTheInputChecksTheirKeys) {
  const Parameters defaults = read_parameters("");
  EXPECT_TRUE(active_effects(defaults).empty());
  EXPECT_GE(effect_catalogue().size(), 4u);
  const Parameters on = read_parameters("", {"effects.microcracks.fraction=0.2", "effects.bond_strength.weibull_modulus=5"});
  EXPECT_EQ(active_effects(on), (std::vector<std::string>{"bond_strength", "microcracks"}));
  EXPECT_DOUBLE_EQ(on.effects.at("microcracks.fraction"), 0.2);
  try {
    read_parameters("", {"effects.microcracks.fraction=1.5"});
    FAIL() << "a fraction above 1 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("valid [0, 1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_parameters("", {"effects.microcracks.bogus=1"}), InputError);
  EXPECT_THROW(read_parameters("", {"effects.bond_strength.seed=1.5"}), InputError);
  EXPECT_THROW(read_parameters("", {"effects.machine_compliance.stiffness_N_per_m=1e8",
                                    "effects.machine_compliance.column_length_mm=100"}),
               InputError);
  EXPECT_THROW(read_parameters("", {"effects.machine_compliance.stiffness_N_per_m=1e8", "platens.type=fem"}), InputError);
}

namespace {

// The strength factors w = T_k / (T A_c) of the intact bonds (c A_c must carry the same factor).
std::vector<double> strength_factors(const Simulation& sim, const Parameters& p) {
  const ContactList& c = sim.contacts();
  const Particles& s = sim.particles();
  std::vector<double> w;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.state[k] != BondState::bonded) continue;
    const double area = contact_area(s.radius[c.a[k]], s.radius[c.b[k]]);
    w.push_back(c.tensile_force_limit[k] / (p.contact.tensile_strength * area));
    EXPECT_NEAR(c.cohesion_force[k] / (p.contact.cohesion * area), w.back(), 1e-12);
  }
  return w;
}

// Mean and standard deviation of `v`.
std::pair<double, double> mean_and_sd(const std::vector<double>& v) {
  double sum = 0.0, sum2 = 0.0;
  for (const double x : v) {
    sum += x;
    sum2 += x * x;
  }
  const double n = static_cast<double>(v.size()), mean = sum / n;
  return {mean, std::sqrt(sum2 / n - mean * mean)};
}

}  // namespace

// Weibull modulus m = 3, unit mean: the drawn factors w = T_k / (T A_c) have mean 1 and coefficient
// of variation sqrt(Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1) = 0.3634, within the sampling error of
// ~1500 bonds (3 standard errors); c A_c carries the same factor; the draw repeats with its seed.
TEST(Effects, BondStrengthFactorsFollowTheirWeibullLaw) {
  Parameters p = test_support::small_specimen();
  p.effects["bond_strength.weibull_modulus"] = 3.0;
  auto sim = make_bonded_simulation(packing(), p);
  const std::vector<double> w = strength_factors(*sim, p);
  const std::size_t n = w.size();
  ASSERT_GT(n, 1000u);
  const auto [mean, sd] = mean_and_sd(w);
  const double cv = sd / mean;
  const double cv_law = std::sqrt(std::tgamma(1.0 + 2.0 / 3.0) / std::pow(std::tgamma(1.0 + 1.0 / 3.0), 2) - 1.0);
  EXPECT_NEAR(cv_law, 0.3634, 1e-3);
  EXPECT_NEAR(mean, 1.0, 3.0 * cv_law / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(cv, cv_law, 3.0 * cv_law / std::sqrt(2.0 * n));  // standard error of a standard deviation
  auto again = make_bonded_simulation(packing(), p);
  EXPECT_EQ(again->contacts().tensile_force_limit, sim->contacts().tensile_force_limit);
  // Off: the bonds are those of the base model, bit for bit.
  auto base = make_bonded_simulation(packing(), test_support::small_specimen());
  p.effects["bond_strength.weibull_modulus"] = 0.0;
  auto off = make_bonded_simulation(packing(), p);
  EXPECT_EQ(off->contacts().tensile_force_limit, base->contacts().tensile_force_limit);
}

// Log-normal, unit mean, CV v = 0.4: ln w has mean -sigma^2 / 2 and standard deviation sigma,
// sigma^2 = ln(1 + v^2), and w has mean 1 and CV 0.4, each within 3 standard errors of ~1500
// bonds; giving both laws at once is refused.
TEST(Effects, BondStrengthFactorsFollowTheirLogNormalLaw) {
  Parameters p = test_support::small_specimen();
  p.effects["bond_strength.lognormal_cv"] = 0.4;
  auto sim = make_bonded_simulation(packing(), p);
  const std::vector<double> w = strength_factors(*sim, p);
  ASSERT_GT(w.size(), 1000u);
  std::vector<double> log_w;
  for (const double x : w) log_w.push_back(std::log(x));
  const double sigma = std::sqrt(std::log(1.0 + 0.16));
  const auto [mean, sd] = mean_and_sd(w);
  const auto [lmean, lsd] = mean_and_sd(log_w);
  const double se = 1.0 / std::sqrt(static_cast<double>(w.size()));
  EXPECT_NEAR(lmean, -0.5 * sigma * sigma, 3.0 * sigma * se);
  EXPECT_NEAR(lsd, sigma, 3.0 * sigma * se / std::sqrt(2.0));
  EXPECT_NEAR(mean, 1.0, 3.0 * 0.4 * se);
  EXPECT_NEAR(sd / mean, 0.4, 0.05);  // the CV of a skewed law converges slowly; ln w above is the sharp check
  EXPECT_THROW(read_parameters("", {"effects.bond_strength.lognormal_cv=0.4", "effects.bond_strength.weibull_modulus=3"}),
               InputError);
}

// A series spring k between ram and platen: from 10 to 30 MPa the ram strain grows by the
// specimen's own strain increment plus the spring's, 20 MPa A / (k H0) (k = 1e8 N/m, about twice
// as compliant as the specimen), so the ram secant modulus over the window is the series
// combination 1 / (1 / E + A / (k H0)) of the base run's, within 2%; the internal gauge, which
// sees the specimen alone, within 2% of the base run's.
TEST(Effects, MachineComplianceGivesTheSeriesModulusAndLeavesTheSpecimenUnchanged) {
  const Parameters base_p = test_support::small_specimen();
  Parameters p = base_p;
  const double k = 1e8;
  p.effects["machine_compliance.stiffness_N_per_m"] = k;
  const TestResult base = uniaxial(base_p, 2e-3), soft = uniaxial(p, 3e-3);
  const double E = 20e6 / (strain_at(base, 30e6) - strain_at(base, 10e6));
  const double series = 1.0 / (1.0 / E + soft.area0 / (k * soft.height0));
  EXPECT_LT(series, 0.6 * E);  // the spring matters
  const double apparent = 20e6 / (strain_at(soft, 30e6) - strain_at(soft, 10e6));
  EXPECT_NEAR(apparent, series, 0.02 * series);
  const double gauge = modulus_between(base, 10e6, 30e6, true);
  EXPECT_NEAR(modulus_between(soft, 10e6, 30e6, true), gauge, 0.02 * gauge);
  // A loading column of the specimen's section: k = E_col A / L.
  Parameters column = base_p;
  column.effects["machine_compliance.column_length_mm"] = 200e9 * soft.area0 / k;  // SI (m): the same k
  column.effects["machine_compliance.column_E_GPa"] = 200e9;
  const TestResult c = uniaxial(column, 3e-3);
  EXPECT_NEAR(20e6 / (strain_at(c, 30e6) - strain_at(c, 10e6)), apparent, 1e-3 * series);
}

// m = 3: the weak bonds break first, so the crack-initiation stress (0.5% of the bonds broken)
// falls well below the uniform specimen's (19 against 39 MPa on the 400-sphere specimen of
// scripts/compare-builds.sh); the elastic gauge modulus, set by the springs, stays within 3%.
TEST(Effects, BondStrengthHeterogeneityStartsCrackingEarlier) {
  const Parameters base_p = test_support::small_specimen();
  Parameters p = base_p;
  p.effects["bond_strength.weibull_modulus"] = 3.0;
  const TestResult base = uniaxial(base_p, 1.5e-3), weak = uniaxial(p, 1.5e-3);
  ASSERT_GT(base.crack_initiation_stress, 0.0);
  ASSERT_GT(weak.crack_initiation_stress, 0.0);
  EXPECT_LT(weak.crack_initiation_stress, 0.75 * base.crack_initiation_stress);
  const double E = modulus_between(base, 5e6, 15e6, true);
  EXPECT_NEAR(modulus_between(weak, 5e6, 15e6, true), E, 0.03 * E);
}

// 30% of the bonds open by up to 1e-4 of their length: unconfined, the gauge modulus at 1-5 MPa
// is well below the intact one (0.82 of it on the 400-sphere specimen) and rises with stress as
// the gaps close, faster than the intact specimen's (a concave toe); after 20 MPa of confinement
// the gaps are closed and the modulus at 1-5 MPa of deviator is the intact one within 7% (0.96).
TEST(Effects, MicrocracksGiveAConcaveToeThatConfinementCloses) {
  const Parameters base_p = test_support::small_specimen();
  Parameters p = base_p;
  p.effects["microcracks.fraction"] = 0.3;
  p.effects["microcracks.max_gap_strain"] = 1e-4;
  const TestResult intact = uniaxial(base_p, 2e-3), cracked = uniaxial(p, 2e-3);
  EXPECT_LT(cracked.n_bonds_initial, 0.75 * intact.n_bonds_initial);
  const double e_intact = modulus_between(intact, 1e6, 5e6, true), e_cracked = modulus_between(cracked, 1e6, 5e6, true);
  const double unconfined_ratio = e_cracked / e_intact;
  EXPECT_LT(unconfined_ratio, 0.9);
  const double toe_intact = modulus_between(intact, 5e6, 15e6, true) / e_intact;
  const double toe_cracked = modulus_between(cracked, 5e6, 15e6, true) / e_cracked;
  EXPECT_GT(toe_cracked, toe_intact + 0.04);
  auto triaxial = [](Parameters q) {
    q.test.type = TestKind::triaxial;
    q.test.confining_pressure = 20e6;
    q.test.max_strain = 3e-4;
    auto sim = make_bonded_simulation(packing(), q);
    return run_laboratory_test(*sim, q);
  };
  const TestResult t_intact = triaxial(base_p), t_cracked = triaxial(p);
  const double confined_ratio = modulus_between(t_cracked, 1e6, 5e6, true) / modulus_between(t_intact, 1e6, 5e6, true);
  EXPECT_GT(confined_ratio, 0.93);
  EXPECT_GT(confined_ratio, unconfined_ratio + 0.06);
}

// Gaps 10x wider (1e-3 of the bond length, the loop's crack_closure candidate) close over a toe
// 10x longer. With 30% of the bonds open, the gauge modulus relative to the intact specimen's
// (400 spheres, peak 60 MPa): gaps 1e-4 read 0.79 at 1-5 MPa and 0.93 at 15-25 MPa (closed);
// gaps 1e-3 read 0.47 and 0.73, still closing (above 25 MPa this specimen is cracking).
TEST(Effects, MicrocracksWithWiderGapsCloseOverALongerToe) {
  const Parameters base_p = test_support::small_specimen();
  Parameters narrow = base_p, wide = base_p;
  narrow.effects["microcracks.fraction"] = wide.effects["microcracks.fraction"] = 0.3;
  narrow.effects["microcracks.max_gap_strain"] = 1e-4;
  wide.effects["microcracks.max_gap_strain"] = 1e-3;
  const TestResult intact = uniaxial(base_p, 2e-3), n = uniaxial(narrow, 2e-3), w = uniaxial(wide, 2e-3);
  auto ratio = [&](const TestResult& r, double lo, double hi) {
    return modulus_between(r, lo, hi, true) / modulus_between(intact, lo, hi, true);
  };
  const double n_early = ratio(n, 1e6, 5e6), n_mid = ratio(n, 15e6, 25e6);
  const double w_early = ratio(w, 1e6, 5e6), w_mid = ratio(w, 15e6, 25e6);
  EXPECT_GT(n_mid, 0.88);               // the narrow gaps have closed by 15 MPa
  EXPECT_LT(w_early, n_early - 0.15);   // more of the wide gaps are open at the start
  EXPECT_LT(w_mid, n_mid - 0.1);        // and still closing at 15-25 MPa
  EXPECT_GT(w_mid, w_early + 0.15);     // the modulus rising as they close: a concave toe
}

// A tilted end face: the platen takes load progressively, so at a given stress (20 MPa) the platen
// strain lags the flat specimen's by about the tilt over the height (0.86 t / H on the 300-sphere
// specimen), in proportion to the tilt (5 and 10 um: ratio 2.02), while the internal gauge's
// strain moves by a small fraction of that (< 7%). (The tilt also lowers the peak, 84 -> 68 MPa
// at 10 um: the load is carried first by one side.)
TEST(Effects, EndNonFlatnessGivesAPlatenSeatingToeThatTheGaugeDoesNotSee) {
  const Parameters base_p = test_support::small_specimen();
  auto run = [&](double tilt) {
    Parameters p = base_p;
    p.effects["end_non_flatness.tilt_um"] = tilt;
    return uniaxial(p, 3e-3);
  };
  const TestResult flat = run(0.0), t5 = run(5e-6), t10 = run(10e-6);
  const double h = flat.height0, level = 20e6;
  const double d5 = strain_at(t5, level) - strain_at(flat, level);
  const double d10 = strain_at(t10, level) - strain_at(flat, level);
  EXPECT_GT(d5, 0.5 * 5e-6 / h);
  EXPECT_LT(d5, 1.2 * 5e-6 / h);
  EXPECT_NEAR(d10 / d5, 2.0, 0.3);
  EXPECT_LT(std::abs(strain_at(t10, level, true) - strain_at(flat, level, true)), 0.15 * d10);
}

// The random relief: each end face spans exactly [0, random_um] over its spheres (peak-to-valley as
// the input says), the two ends differ, the same seed repeats it, and a tilt adds t (1 + x / R) / 2.
TEST(Effects, EndNonFlatnessReliefSpansItsAmplitude) {
  Parameters p = test_support::small_specimen();
  p.effects["end_non_flatness.random_um"] = 10e-6;
  auto relief_of = [&](const Parameters& q) {
    auto sim = make_bonded_simulation(packing(), q);
    LaboratoryTest test(*sim, q);
    std::vector<std::vector<double>> r;
    for (const Wall& w : test.simulation().walls()) r.push_back(w.relief);
    return r;
  };
  const auto r = relief_of(p);
  ASSERT_EQ(r.size(), 2u);  // the two platens (uniaxial: no lateral wall)
  for (const auto& face : r) {
    ASSERT_EQ(face.size(), packing().size());
    EXPECT_DOUBLE_EQ(*std::min_element(face.begin(), face.end()), 0.0);
    EXPECT_NEAR(*std::max_element(face.begin(), face.end()), 10e-6, 1e-18);
  }
  EXPECT_NE(r[0], r[1]);
  EXPECT_EQ(relief_of(p), r);
  Parameters tilt = test_support::small_specimen();
  tilt.effects["end_non_flatness.tilt_um"] = 4e-6;
  const auto t = relief_of(tilt);
  const double radius = 0.5 * tilt.specimen.diameter;
  for (std::size_t i = 0; i < packing().size(); ++i)
    EXPECT_NEAR(t[0][i], 4e-6 * 0.5 * (1.0 + packing().position[i].x() / radius), 1e-18);
}

namespace {

// Two bonded spheres of radius r at 2 r along x, both kinematic, with the effects of `settings`.
std::unique_ptr<Simulation> bonded_pair(const Parameters& p, double r) {
  Particles s;
  s.resize(2);
  s.position[1] = Vec3(2.0 * r, 0.0, 0.0);
  s.radius = {r, r};
  s.set_masses(2650, 1);
  s.prescribed = {1, 1};
  auto sim = make_bonded_simulation(std::move(s), p);
  sim->set_time_step(1e-8);
  return sim;
}

// Spins sphere 1 at `omega` (rad/s) for n steps with sphere 0 held, then evaluates at rest.
void spin(Simulation& sim, const Vec3& omega, int n) {
  sim.particles().angular_velocity[1] = omega;
  sim.run(n);
  sim.particles().angular_velocity[1].setZero();
  sim.step();
}

Parameters bond_moment_parameters(double beta_b, double beta_t, double contribution) {
  Parameters p = read_parameters("", {"effects.bond_moments.bending_stiffness_factor=" + std::to_string(beta_b),
                                      "effects.bond_moments.twisting_stiffness_factor=" + std::to_string(beta_t),
                                      "effects.bond_moments.moment_contribution=" + std::to_string(contribution)});
  p.integration.local_damping = 0.0;
  return p;
}

}  // namespace

// Closed forms for two spheres of radius R, D_eq = 2R, held apart at D_eq (F_n = 0): a twist theta
// of B about the normal gives the moment -k_t theta on B and +k_t theta on A, no force; a rotation
// theta about an axis on the contact plane gives -(k_b + K_s R^2) theta on B (the bending spring
// plus the shear spring at the lever arm R), (k_b - K_s R^2) theta on A and the shear force
// K_s R theta; k_b = beta_b K_n D_eq^2 / 16, k_t = beta_t K_s D_eq^2 / 8.
TEST(Effects, BondMomentsFollowTheTwoSphereMomentRotationClosedForm) {
  const double r = 0.7e-3, beta_b = 1.5, beta_t = 0.8;
  const Parameters p = bond_moment_parameters(beta_b, beta_t, 1.0);
  const double d = 2.0 * r, kn = pi * p.contact.E_c * d / 4.0, ks = p.contact.ks_kn * kn;
  const double kb = beta_b * kn * d * d / 16.0, kt = beta_t * ks * d * d / 8.0;
  const double theta = 2e-4;  // rad, well inside the elastic range
  {
    auto sim = bonded_pair(p, r);
    spin(*sim, Vec3(theta / (1000 * 1e-8), 0, 0), 1000);
    const Particles& s = sim->particles();
    EXPECT_NEAR(s.torque[1].x(), -kt * theta, 1e-9 * kt * theta);
    EXPECT_NEAR(s.torque[0].x(), kt * theta, 1e-9 * kt * theta);
    EXPECT_LT(s.torque[1].tail<2>().norm(), 1e-9 * kt * theta);
    EXPECT_LT(s.force[1].norm(), 1e-6 * ks * r * theta);
    EXPECT_NEAR(sim->energy().bond_moment_spring, 0.5 * kt * theta * theta, 1e-8 * kt * theta * theta);
  }
  {
    auto sim = bonded_pair(p, r);
    spin(*sim, Vec3(0, 0, theta / (1000 * 1e-8)), 1000);
    const Particles& s = sim->particles();
    EXPECT_NEAR(s.torque[1].z(), -(kb + ks * r * r) * theta, 1e-9 * kb * theta);
    EXPECT_NEAR(s.torque[0].z(), (kb - ks * r * r) * theta, 1e-9 * kb * theta);
    EXPECT_NEAR(s.force[1].y(), ks * r * theta, 1e-9 * ks * r * theta);
    EXPECT_NEAR(sim->energy().bond_moment_spring, 0.5 * kb * theta * theta, 1e-8 * kb * theta * theta);
  }
  {  // the paper's model: no bond moment at all, only the shear spring's
    Parameters off = p;
    off.effects.clear();
    auto sim = bonded_pair(off, r);
    spin(*sim, Vec3(0, 0, theta / (1000 * 1e-8)), 1000);
    EXPECT_NEAR(sim->particles().torque[1].z(), -ks * r * r * theta, 1e-9 * ks * r * r * theta);
  }
}

// The moments break a bond where their rim stress reaches the strength (BondRimLoad): in twist
// when 2 f |M_t| / r_c = c A_c, in bending when 4 f |M_b| / r_c = T A_c (f the moment-contribution
// factor, F_n = 0); the broken bond then carries no moment.
TEST(Effects, BondMomentsBreakABondAtTheRimStrength) {
  const double r = 0.7e-3, f = 0.5;
  const Parameters p = bond_moment_parameters(1.0, 1.0, f);
  const double d = 2.0 * r, kn = pi * p.contact.E_c * d / 4.0, ks = p.contact.ks_kn * kn;
  const double kb = kn * d * d / 16.0, kt = ks * d * d / 8.0, area = pi * r * r;
  const double twist_limit = p.contact.cohesion * area * r / (2.0 * f * kt);
  const double bend_limit = p.contact.tensile_strength * area * r / (4.0 * f * kb);
  for (const auto& [axis, limit, mode] : {std::tuple{Vec3::UnitX(), twist_limit, FailureMode::shear},
                                          std::tuple{Vec3::UnitZ(), bend_limit, FailureMode::tensile}}) {
    auto sim = bonded_pair(p, r);
    const double dtheta = limit / 999.5;  // per step: the limit falls half-way through step 1000
    sim->particles().angular_velocity[1] = axis * (dtheta / sim->time_step());
    int steps = 0;
    while (sim->failures().empty() && steps < 2000) {
      sim->step();
      ++steps;
    }
    ASSERT_EQ(sim->failures().size(), 1u);
    EXPECT_EQ(sim->failures()[0].mode, mode);
    // Step k sees the rotation k dtheta: the first step past the limit breaks the bond.
    EXPECT_EQ(steps, 1000);
    sim->particles().angular_velocity[1].setZero();
    sim->step();
    EXPECT_EQ(sim->contacts().bond_moment[0].norm(), 0.0);
    EXPECT_EQ(sim->particles().torque[1].norm(), 0.0);  // F_n = 0: the broken contact carries nothing
  }
}

namespace {

// Two spheres of radius r, both kinematic, unbonded and pressed together by `overlap` (m) past the
// equilibrium distance a late contact is born with: they start beyond bonding reach and are moved in.
std::unique_ptr<Simulation> pressed_pair(const Parameters& p, double r, double overlap) {
  Particles s;
  s.resize(2);
  const double d_eq = new_contact_equilibrium_distance(p.contact, r, r);
  s.position[1] = Vec3(d_eq + 0.02 * r, 0.0, 0.0);
  s.radius = {r, r};
  s.set_masses(2650, 1);
  s.prescribed = {1, 1};
  auto sim = make_bonded_simulation(std::move(s), p);
  EXPECT_EQ(sim->contacts().count(BondState::bonded), 0u);
  sim->particles().position[1].x() = d_eq - overlap;
  sim->set_time_step(1e-8);
  sim->step();
  return sim;
}

Parameters rolling_parameters(double mu_r, double f_r) {
  Parameters p = read_parameters("", {"effects.rolling_resistance.rolling_friction=" + std::to_string(mu_r),
                                      "effects.rolling_resistance.rolling_stiffness_factor=" + std::to_string(f_r)});
  p.integration.local_damping = 0.0;
  return p;
}

}  // namespace

// Closed form for two unbonded spheres of radius r pressed together (F_n = K_n delta) and rolled on
// each other without slip (A spun by +omega, B by -omega about an axis on the contact plane, so the
// contact points move together and the shear spring stays unloaded): after a rotation theta of
// each, the relative rotation is 2 theta and the moment on B is +2 k_r theta (on A the opposite),
// k_r = f_r K_s R_r^2, R_r = r / 2, until it slips at mu_r R_r F_n, where it stays while rolling on.
TEST(Effects, RollingResistanceFollowsItsSpringAndSlipsAtTheRollingFriction) {
  const double r = 0.7e-3, mu_r = 0.2, f_r = 1.5, overlap = 1e-6;
  const Parameters p = rolling_parameters(mu_r, f_r);
  auto sim = pressed_pair(p, r, overlap);
  ASSERT_EQ(sim->contacts().size(), 1u);
  ASSERT_EQ(sim->contacts().state[0], BondState::residual);
  const double d_eq = sim->contacts().equilibrium_distance[0], kn = pi * p.contact.E_c * d_eq / 4.0;
  const double ks = p.contact.ks_kn * kn, fn = kn * overlap, r_r = 0.5 * r;
  const double k_r = f_r * ks * r_r * r_r, m_limit = mu_r * r_r * fn;
  EXPECT_NEAR(sim->particles().force[1].x(), fn, 1e-9 * fn);
  const double theta_slip = m_limit / (2.0 * k_r);
  const double dtheta = 0.2 * theta_slip / 1000.0;  // per step and sphere: elastic for 1000 steps
  auto roll = [&](int n) {
    sim->particles().angular_velocity[0] = Vec3(0, 0, dtheta / 1e-8);
    sim->particles().angular_velocity[1] = Vec3(0, 0, -dtheta / 1e-8);
    sim->run(n);
  };
  roll(1000);
  const Particles& s = sim->particles();
  const double m = 2.0 * k_r * 1000 * dtheta;
  EXPECT_NEAR(s.torque[1].z(), m, 1e-6 * m);
  EXPECT_NEAR(s.torque[0].z(), -m, 1e-6 * m);
  EXPECT_LT(s.torque[1].head<2>().norm(), 1e-9 * m);
  EXPECT_LT(std::abs(s.force[1].y()), 1e-9 * fn);  // rolling without slip: no shear force
  EXPECT_NEAR(sim->energy().rolling_spring, 0.5 * m * m / k_r, 1e-6 * m * m / k_r);
  roll(9000);  // to 2 theta_slip: slipping
  EXPECT_NEAR(s.torque[1].z(), m_limit, 1e-9 * m_limit);
  EXPECT_NEAR(s.torque[0].z(), -m_limit, 1e-9 * m_limit);
  // Released: the contact opens and its moment is gone.
  sim->particles().angular_velocity[0].setZero();
  sim->particles().angular_velocity[1].setZero();
  sim->particles().position[1].x() = d_eq + 0.01 * r;
  sim->step();
  EXPECT_EQ(sim->contacts().bond_moment[0].norm(), 0.0);
  EXPECT_EQ(sim->particles().torque[1].norm(), 0.0);
}

// Bonds are the bond_moments effect's: an intact bond rolled the same way carries no rolling moment,
// and without the effect an unbonded contact rolls freely (the paper's model).
TEST(Effects, RollingResistanceLeavesBondsAndThePapersModelAlone) {
  const double r = 0.7e-3, theta = 1e-4;
  {
    auto sim = bonded_pair(rolling_parameters(0.2, 1.0), r);
    ASSERT_EQ(sim->contacts().state[0], BondState::bonded);
    sim->particles().angular_velocity[0] = Vec3(0, 0, theta / (1000 * 1e-8));
    sim->particles().angular_velocity[1] = Vec3(0, 0, -theta / (1000 * 1e-8));
    sim->run(1000);
    EXPECT_EQ(sim->contacts().bond_moment[0].norm(), 0.0);
    EXPECT_EQ(sim->energy().rolling_spring, 0.0);
  }
  {
    Parameters off = rolling_parameters(0.2, 1.0);
    off.effects.clear();
    auto sim = pressed_pair(off, r, 1e-6);
    sim->particles().angular_velocity[0] = Vec3(0, 0, theta / (1000 * 1e-8));
    sim->particles().angular_velocity[1] = Vec3(0, 0, -theta / (1000 * 1e-8));
    sim->run(1000);
    EXPECT_LT(std::abs(sim->particles().torque[1].z()), 1e-12);
    EXPECT_FALSE(sim->contacts().bond_moment_springs);
  }
}
