// Integration tests of the first laboratory test: unconfined compression between rigid
// frictionless platens on a small random specimen.
#include "dem/packing.hpp"
#include "dem/bonded_specimen.hpp"
#include "dem/laboratory_test.hpp"
#include "small_specimen.hpp"
#include "verification/elastic_probe.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

using namespace dem;
using test_support::small_specimen;

namespace {
const Particles& packing() { return test_support::small_packing(); }
}  // namespace

TEST(Uniaxial, RunsToPostPeakAndCrackLogMatchesBondStates) {
  const Parameters p = small_specimen();
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  EXPECT_EQ(r.stop_reason, "post_peak");
  // Every bond that was lost is in the failure log, once.
  const std::int64_t broken = sim->n_failures(FailureMode::tensile) + sim->n_failures(FailureMode::shear);
  EXPECT_EQ(static_cast<std::int64_t>(r.n_bonds_initial - r.n_bonds_final), broken);
  EXPECT_EQ(static_cast<std::int64_t>(sim->failures().size()),
            broken + sim->n_failures(FailureMode::residual));
  // Before any failure, the two platens carry the same force (quasi-static loading).
  for (const HistoryRow& row : r.history) {
    if (row.n_tensile + row.n_shear > 0) break;
    const double mean = 0.5 * (row.stress_top + row.stress_bottom);
    if (mean > 0.2 * r.axial.macro.peak_stress) {
      EXPECT_NEAR(row.stress_top / row.stress_bottom, 1.0, 0.05);
    }
  }
}

// The laboratory test loads at constant platen velocity; the equilibrium probe
// (verification/elastic_probe) holds two states to equilibrium without failure, here at 1e-3 and
// 2e-3 of platen strain (past this small specimen's seating, seating strain 7e-4; about 15 to 60
// MPa). Quasi-static loading before damage must give the same elastic response: the test's gauge
// modulus over 10-30 MPa (no bond broken yet) against the probe's gauge increment. The 40-60%-of-
// peak moduli of this specimen already carry damage (crack initiation lies below 50% of the peak)
// and are not compared.
TEST(Uniaxial, QuasiStaticModuliAgreeWithTheEquilibriumProbe) {
  const Parameters p = small_specimen();
  auto sim = make_bonded_simulation(packing(), p);
  const TestResult r = run_laboratory_test(*sim, p);
  Parameters q = p;
  q.test.max_strain = 2e-3;
  const verification::ElasticProbeResult probe = verification::elastic_compression(packing(), q);
  const double e_test = test_support::gauge_modulus_between(r, 10e6, 30e6);
  std::printf("test: gauge E at 10-30 MPa %.4g GPa; 40-60%%: platen E %.4g, gauge E %.4g, seating %.3g (gauge %.3g); "
              "probe: platen E %.4g nu %.4f, gauge E %.4g nu %.4f\n",
              e_test * 1e-9, r.axial.macro.platen.E_average * 1e-9, r.axial.macro.gauge.E_average * 1e-9,
              r.axial.macro.platen.seating_strain, r.axial.macro.gauge.seating_strain, probe.platen.E * 1e-9, probe.platen.nu,
              probe.gauge.E * 1e-9, probe.gauge.nu);
  EXPECT_NEAR(e_test / probe.gauge.E, 1.0, 0.05);
  EXPECT_GT(r.axial.macro.platen.seating_strain, 0.0);  // the rough ends seat: a toe in the platen strain
  EXPECT_LT(std::abs(r.axial.macro.gauge.seating_strain), 0.2 * r.axial.macro.platen.seating_strain);  // not in the gauge
}

// Quasi-static loading: halving the default strain rate leaves the stress-strain curve before
// damage and the peak strength where they were. Past crack initiation one run is one realization
// of a chaotic system, and a change of the time step (which the rate's half is) or of round-off
// is a new one: the peaks are compared as the mean of their differences over packings (seeds 1-4,
// each at both rates), against the scatter of those differences. Measured (stop 37, `rockdem
// run` on this specimen, seeds 1-5, 1.25 against 2.5 1/s): differences -9.9, +2.1, -6.6, +5.3,
// -4.2 MPa (mean -2.7 +- 2.8), and +1.4, +11.4, -3.1, +6.9, -1.7 (+3.0 +- 2.7) with the stop-36
// engine: no rate effect beyond 3% is resolved. Strength-jitter realizations (1 + 1e-4 k) on one
// packing do not sample this: three of them read -8% with one engine and +9% with the other,
// each "significant" against their own scatter. Until stop 36 this test compared one run at each
// rate (97.9 against 96.6 MPa at stop 26).
TEST(Uniaxial, HalvingTheStrainRateChangesTheCurveAndStrengthLittle) {
  constexpr int packings = 4;
  auto stress_at = [](const TestResult& r, double strain) {
    for (const HistoryRow& row : r.history)
      if (row.axial_strain >= strain) return 0.5 * (row.stress_top + row.stress_bottom);
    return 0.0;
  };
  std::vector<double> difference;
  double mean_peak = 0.0;
  for (int seed = 1; seed <= packings; ++seed) {
    Parameters p = small_specimen();
    p.specimen.seed = static_cast<std::uint64_t>(seed);
    const Particles specimen = seed == 1 ? packing() : random_packing(p);
    auto a = make_bonded_simulation(specimen, p);
    const TestResult ra = run_laboratory_test(*a, p);
    p.test.strain_rate *= 0.5;
    auto b = make_bonded_simulation(specimen, p);
    const TestResult rb = run_laboratory_test(*b, p);
    // Before damage each packing's curve is the same at either rate.
    for (const double e : {1e-3, 1.5e-3}) {
      const double sa = stress_at(ra, e), sb = stress_at(rb, e);
      ASSERT_GT(sa, 0.0);
      EXPECT_NEAR(sb / sa, 1.0, 0.03) << "at strain " << e << ", seed " << seed;
    }
    difference.push_back(rb.axial.macro.peak_stress - ra.axial.macro.peak_stress);
    mean_peak += ra.axial.macro.peak_stress / packings;
    std::printf("seed %d: peak %.1f MPa at 2.5 1/s, %.1f at 1.25\n", seed, ra.axial.macro.peak_stress * 1e-6,
                rb.axial.macro.peak_stress * 1e-6);
  }
  double mean = 0.0, var = 0.0;
  for (const double d : difference) mean += d / packings;
  for (const double d : difference) var += (d - mean) * (d - mean) / (packings - 1);
  const double se = std::sqrt(var / packings);
  std::printf("peak at 1.25 - at 2.5 1/s: %.1f +- %.1f MPa over %d packings (mean peak %.1f MPa)\n", mean * 1e-6,
              se * 1e-6, packings, mean_peak * 1e-6);
  // A rate effect is what stands out of the realizations' scatter: within 5% of the peak, or
  // within two standard errors of the mean difference where the scatter is wider.
  EXPECT_LT(std::abs(mean), std::max(0.05 * mean_peak, 2.0 * se));
}

// The paper's model, and with the rolling moments of broken contacts (effect rolling_resistance),
// which the gather adds per sphere in contact order as the forces.
TEST(Determinism, OneTwoAndThreeThreadsGiveIdenticalForces) {
  Parameters rolling = small_specimen();
  rolling.effects["rolling_resistance.rolling_friction"] = 0.3;
  for (const Parameters& p : {small_specimen(), rolling}) {
    auto run = [&](int threads) {
      omp_set_num_threads(threads);
      auto sim = make_bonded_simulation(packing(), p);
      Parameters q = p;
      q.test.max_strain = 0.004;  // well into cracking
      run_laboratory_test(*sim, q);
      return std::make_tuple(sim->particles().force, sim->particles().torque, sim->failures().size());
    };
    const auto one = run(1);
    // Two threads, and three on two cores: their shares of the loops follow their measured speeds
    // (work_split.hpp) and so differ from run to run, which must change nothing.
    for (const int threads : {2, 3}) {
      const auto many = run(threads);
      const std::string what = std::to_string(threads) + " threads" + (p.effects.empty() ? "" : ", rolling resistance");
      ASSERT_EQ(std::get<0>(one).size(), std::get<0>(many).size());
      EXPECT_EQ(std::get<2>(one), std::get<2>(many)) << what;
      for (std::size_t i = 0; i < std::get<0>(one).size(); ++i) {
        EXPECT_EQ(std::get<0>(one)[i], std::get<0>(many)[i]) << "particle " << i << ", " << what;
        EXPECT_EQ(std::get<1>(one)[i], std::get<1>(many)[i]) << "particle " << i << ", " << what;
      }
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

TEST(Instability, TooLargeATimeStepStopsWithAMessage) {
  const Parameters p = small_specimen();
  auto sim = make_bonded_simulation(packing(), p);
  sim->set_time_step(20.0 * sim->critical_time_step());
  sim->particles().velocity[0] = Vec3(1.0, 0, 0);
  try {
    sim->run(2000);
    FAIL() << "no instability detected";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("timestep_safety"), std::string::npos);
  }
}
