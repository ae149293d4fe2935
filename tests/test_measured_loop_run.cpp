// The measured-data loop blind (issue 13), on the 300-sphere specimen of --quick: a dataset the model
// made with an effect nobody declares in it (calibration/synthetic_dataset.hpp, what make-dataset
// writes), the loop run on it with exactly the settings of `verify --suite measured --quick`. The
// planted values differ from the loop's probe values (calibration/effect_candidates.cpp).
// scripts/blind-study.sh runs every effect of the catalogue and two distortions outside it.
#include "calibration/effect_candidates.hpp"
#include "calibration/measured_loop.hpp"
#include "calibration/strength_calibration.hpp"
#include "calibration/synthetic_dataset.hpp"
#include "dem/bonded_specimen.hpp"
#include "dem/laboratory_test.hpp"
#include "dem/packing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

using namespace calibration;

namespace {

struct Blind {
  LoopSettings settings = loop_settings(true, {}, 2);
  dem::Particles packing = dem::make_specimen(settings.base);

  Dataset make(const std::string& effect, double value, const SyntheticOptions& o = {}) const {
    dem::Parameters p = settings.base;
    if (!effect.empty()) {
      const double E = compliance_reference_E(packing, p, 1);
      p = with_effect(p, effect_candidate(effect), value, E);
    }
    return synthetic_dataset("case", p, packing, o, settings.jobs);
  }

  LoopOutcome loop(const Dataset& d, const std::string& dir, bool resume = false) const {
    const auto path = std::filesystem::temp_directory_path() / ("rockdem_loop_run_" + dir);
    if (!resume) std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    History h(path / "history.jsonl", settings.as_json(d, packing_fingerprint(packing)), resume);
    return run_measured_loop(d, packing, settings, h);
  }
};

double error_before(const LoopOutcome& o) { return to_json(o)["error_before_rms_percent"].get<double>(); }
double error_after(const LoopOutcome& o) { return to_json(o)["error_after_rms_percent"].get<double>(); }

}  // namespace

// Machine compliance at k_specimen / k_machine = 1.5, curves from the ram: the loop must name it,
// recover the ratio within two of the sd it states, that sd below 20% of the ratio (an informative
// recovery), and cut the pre-peak error at least 3x. Until stop 28 the ratio was planted at 0.5,
// but against the quick specimen's seating modulus (14.7 GPa, see
// CalibrationRun.QuickPresetProbesPastTheSeatingToe): 2.8 against its true 82.8 GPa. Read against
// the true E, 0.5 is a weak compliance (blind case02: error 8.5% before against a floor of 6.1%, no
// 3x cut to be had), so the test plants 1.5: the ram E falls from ~52 to ~27 GPa.
// Measured at stop 28 it FAILS on the sd: explained, machine compliance 1.148 +- 0.436 (29% of the
// ratio), within 2 sd and a 3x cut or more; the ram E and the gauge nu of the realizations at the
// fitted value scatter widely (13-29 GPa, 0.28-0.55: verification/results/measured_loop_blind_study.md).
// Stop 31, with the sd read from chi2's profile as well (searched_value_sd): still named, within
// 2 sd, and still failing on the sd alone, 0.467 (31%); 6.1 min alone on 2 cores.
// Stop 32, with the own-noise test on the realizations' mean (within_own_noise): the same.
// ~25 model runs, 10.4 min alone on 2 cores and over the 15-min limit beside the rest of the suite
// (CI of stop 26): label `slow` with the other blind cases (`ctest --test-dir build -L slow`).
TEST(MeasuredLoopSlow, NamesAPlantedMachineComplianceRecoversItAndCutsTheError) {
  const Blind b;
  const double planted = 1.5;
  const LoopOutcome o = b.loop(b.make("machine_compliance", planted), "compliance");
  ASSERT_EQ(o.verdict, "explained");
  EXPECT_EQ(o.effect, "machine_compliance");
  EXPECT_LE(std::abs(o.value - planted), 2.0 * o.sigma) << o.value << " +- " << o.sigma;
  EXPECT_LT(o.sigma, 0.2 * planted);
  EXPECT_GE(error_before(o), 3.0 * error_after(o));
  EXPECT_EQ(o.ranking.front().effect, "machine_compliance");
}

// A load cell zeroed 8 MPa low: a distortion outside the catalogue, which no effect may claim.
// ~12 min on 2 cores: label `slow`, outside the default suite (`ctest --test-dir build -L slow`).
TEST(MeasuredLoopSlow, ALoadCellOffsetStaysUnexplained) {
  const Blind b;
  SyntheticOptions o;
  o.load_cell_offset = 8e6;
  const LoopOutcome r = b.loop(b.make("", 0.0, o), "load_cell");
  EXPECT_NE(r.verdict, "explained");
  EXPECT_TRUE(r.effect.empty());
}

// A rock whose contacts are stiffer in shear than the base's (K_s/K_n 0.3 against the paper's
// 0.085; the Stage II finding on LdB, verification/results/stage2_study.md), with no effect: the
// start misfits it beyond its 95% point, and the base fit with fit_ks_kn (E_c and the strengths
// re-fitted at each value) must recover 0.3 within two of the sd it states, that sd informative
// (below half the value), and leave a residual the loop adds nothing to.
TEST(MeasuredLoop, FitsAStiffnessRatioTheStartMisses) {
  Blind b;
  b.settings.fit_ks_kn = true;
  const double planted = 0.3;
  Blind truth = b;
  truth.settings.base.contact.ks_kn = planted;
  const LoopOutcome o = b.loop(truth.make("", 0.0), "ks_kn");
  const StiffnessRatioFit& f = o.stiffness_ratio;
  std::cout << "K_s/K_n " << f.value << " +- " << f.sigma << " (" << f.interval.lo << " to " << f.interval.hi << "), chi2 "
            << f.chi2_value << " against " << f.chi2_start << " at " << f.start << "; tried";
  for (const auto& [v, chi2] : f.path) std::cout << " " << v << ": " << chi2;
  std::cout << "; verdict " << o.verdict << ", chi2 " << o.base.all.value << " (95% point " << o.chi2_95 << ")" << std::endl;
  ASSERT_TRUE(f.searched);
  EXPECT_EQ(f.start, b.settings.base.contact.ks_kn);
  EXPECT_GT(f.chi2_start, chi_square_95(o.base.all.segments));
  EXPECT_LT(f.chi2_value, f.chi2_start);
  ASSERT_TRUE(std::isfinite(f.sigma)) << f.value;
  EXPECT_LE(std::abs(f.value - planted), 2.0 * f.sigma) << f.value << " +- " << f.sigma;
  EXPECT_LT(f.sigma, 0.5 * f.value);
  // The values chi2 does not tell from the chosen one are bounded on both sides: with the search's
  // K_s/K_n not reaching the model (broken on purpose, stop 41) chi2 was flat from 0.6 to the bound
  // 1, and 0.775 +- 0.261 passed the 2-sd test, its interval 0.548 to 1 open at the bound. (Measured
  // at stop 41: 0.226 +- 0.049, interval 0.209 to 0.290, so the planted 0.3 lies 1.5 sd off and
  // just outside that interval, which is a 1-sd span; chi2 19.8 against 126.6 at the start.)
  EXPECT_FALSE(f.interval.lo_open || f.interval.hi_open);
  EXPECT_EQ(o.fitted.contact.ks_kn, f.value);
  // The report says how the value was chosen: the least chi2 tried, or the parabola's vertex, run
  // there and so one of the values tried, inside their span.
  const auto least = std::min_element(f.path.begin(), f.path.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
  if (f.at_vertex) {
    EXPECT_GT(f.value, f.path.front().first);
    EXPECT_LT(f.value, f.path.back().first);
    EXPECT_TRUE(std::any_of(f.path.begin(), f.path.end(), [&](const auto& t) { return t.first == f.value && t.second == f.chi2_value; }));
  } else {
    EXPECT_EQ(f.value, least->first);
    EXPECT_EQ(f.chi2_value, least->second);
  }
  EXPECT_EQ(o.verdict, "nothing_added") << o.base.all.value << " against " << o.chi2_95;
}

// No effect: the residual is the noise and the model's own scatter, and nothing is added. Then the
// loop is cut back to its first two model runs and resumed: the same outcome, those two read back.
// The dataset, made in the platens' reading, says it does not know its strain measure: the loop
// reads it as the platens' and checks both readings on the start's realizations; the reading the
// curves were made in scores lower (on the quick specimen the platens read a seating toe that the
// gauges do not: CalibrationRun.QuickPresetProbesPastTheSeatingToe).
TEST(MeasuredLoop, AddsNothingWithoutAnEffectAndResumesToTheSameOutcome) {
  const Blind b;
  Dataset d = b.make("", 0.0);
  ASSERT_EQ(d.strain_measure, StrainMeasure::platen);
  d.strain_measure = StrainMeasure::unknown;
  const LoopOutcome o = b.loop(d, "none");
  EXPECT_EQ(o.verdict, "nothing_added");
  EXPECT_TRUE(o.fits.empty());
  EXPECT_LE(o.base.all.value, o.chi2_95);
  EXPECT_EQ(o.strain_measure, "platen");
  ASSERT_EQ(o.strain_reading_check.size(), 2u);
  const StrainReadingCheck &platen = o.strain_reading_check[0], &gauge = o.strain_reading_check[1];
  EXPECT_EQ(platen.reading, "platen");
  EXPECT_EQ(gauge.reading, "gauge");
  ASSERT_EQ(platen.chi2.size(), 4u);
  ASSERT_EQ(gauge.chi2.size(), 4u);
  EXPECT_EQ(platen.chi2.front(), o.base_realization_chi2.front());  // the loop's own reading, the same scoring
  EXPECT_GT(*std::min_element(gauge.chi2.begin(), gauge.chi2.end()), *std::max_element(platen.chi2.begin(), platen.chi2.end()));
  // make-dataset writes the unconfined test's gauge E and nu as the laboratory's: each is one term
  // of chi2 beside the 3 tests' 4 segments, and the model's own nu is the laboratory's within noise.
  EXPECT_EQ(o.base.all.segments, 3 * 4 + 2);
  ASSERT_TRUE(std::isfinite(o.base.lab_poisson_z));
  EXPECT_LT(std::abs(o.base.lab_poisson_z), 3.0);
  EXPECT_GT(o.scatter_nu_sd, 0.0);

  const auto history = std::filesystem::temp_directory_path() / "rockdem_loop_run_none" / "history.jsonl";
  std::vector<std::string> lines;
  {
    std::ifstream in(history);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_GE(lines.size(), 4u);  // settings + at least three runs
  {
    std::ofstream out(history, std::ios::trunc);
    for (int k = 0; k < 3; ++k) out << lines[k] << "\n";
  }
  const LoopOutcome again = b.loop(d, "none", true);
  EXPECT_EQ(again.reused, 2);
  EXPECT_EQ(again.runs, o.runs);
  EXPECT_EQ(again.verdict, o.verdict);
  EXPECT_EQ(again.base.all.value, o.base.all.value);  // bit for bit: jobs are pure functions
  // Read back whole, the loop states what its runs cost when they were made, not its read.
  const LoopOutcome read = b.loop(d, "none", true);
  EXPECT_EQ(read.reused, read.runs);
  EXPECT_GT(again.run_wall_s, 10.0 * read.wall_s);
  EXPECT_EQ(read.run_wall_s, again.run_wall_s);
}

// Why the loop offers realizations that reorder the failures (measured_loop.hpp, Realizations):
// on the unconfined test of the 300-sphere specimen, every bond's strengths x 1.001 replays the
// first 100 failures, the same bonds (98-99%), while per-bond factors of CV 0.01 (mean moved by
// ~0.03%) change some of them. How many is itself chaotic: seeds 1, 2 keep 70% of them (mean) in
// the Release build, 93% in the Debug + sanitizer build (the order of floating-point operations
// differs), against 98% and 100% for x 1.001. So the test asks that the jitter keep at least 5
// points fewer than the scaling, in any build (with CV 1e-4 it keeps 99.5%: the test fails).
TEST(Realizations, StrengthScalingReplaysTheEarlyFailuresAndBondOrderReordersThem) {
  dem::Parameters base = loop_settings(true, {}, 1).base;
  base.test.type = dem::TestKind::uniaxial;
  base.test.max_strain = 0.0035;  // the 100th failure comes at ~0.003, the peak at 0.0042
  const dem::Particles packing = dem::make_specimen(base);
  constexpr std::size_t first = 100;
  const auto first_failed = [&packing](const dem::Parameters& p) {
    auto sim = dem::make_bonded_simulation(packing, p);
    dem::run_laboratory_test(*sim, p);
    std::vector<std::pair<int, int>> bonds;
    for (const dem::FailureEvent& f : sim->failures()) {
      const std::pair<int, int> b{f.a, f.b};
      if (std::find(bonds.begin(), bonds.end(), b) == bonds.end()) bonds.push_back(b);
      if (bonds.size() == first) break;
    }
    return bonds;
  };
  const auto shared = [](const std::vector<std::pair<int, int>>& x, const std::vector<std::pair<int, int>>& y) {
    std::size_t n = 0;
    for (const auto& b : x) n += std::find(y.begin(), y.end(), b) != y.end();
    return static_cast<double>(n) / static_cast<double>(x.size());
  };
  const auto reference = first_failed(base);
  ASSERT_EQ(reference.size(), first);
  const auto scaled = realization_parameters(base, Realizations::strength_scaling);
  const auto reordered = realization_parameters(base, Realizations::bond_order);
  const double replayed = shared(reference, first_failed(scaled[0].second));  // x 1.001
  double reordered_shared = 0.0;
  for (int r = 0; r < 2; ++r) reordered_shared += 0.5 * shared(reference, first_failed(reordered[r].second));
  std::cout << "of the first " << first << " failures, the same bonds: strengths x 1.001 " << replayed
            << ", bond order (seeds 1, 2, mean) " << reordered_shared << std::endl;
  EXPECT_GE(replayed, 0.95);
  EXPECT_LE(reordered_shared, replayed - 0.05);
}
