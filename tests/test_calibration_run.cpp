// A strength calibration on the small specimen (calibration/strength_calibration.hpp): killed and
// resumed it gives the same history as an uninterrupted one, with another number of jobs.
#include "small_specimen.hpp"

#include "calibration/strength_calibration.hpp"
#include "dem/input.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace calibration;
namespace fs = std::filesystem;

namespace {
StrengthCalibrationSettings small_calibration() {
  StrengthCalibrationSettings s;
  s.target = "synthetic";
  s.pressures = {0.0, 5e6};
  s.measured_sigma_1 = {150e6, 200e6};
  s.budget = 4;
  s.start_design = 2;
  s.batch = 2;
  s.tolerance = 0.0;  // run the whole budget
  s.base = test_support::small_specimen();
  s.base.test.max_strain = 0.006;
  s.packing_fingerprint = packing_fingerprint(test_support::small_packing());
  return s;
}
}  // namespace

namespace {

// The uninterrupted run (2 jobs) against one killed after its first evaluation, mid-way through
// appending the second (a torn line), and resumed with 1 job: the same points, objectives and
// peaks, bit for bit; the resumed run computes only the evaluations the history lacked.
void check_resume(const StrengthCalibrationSettings& s) {
  const fs::path dir = fs::temp_directory_path() / ("rockdem_calibration_run_" + s.optimizer);
  fs::remove_all(dir);
  fs::create_directories(dir / "full");
  fs::create_directories(dir / "killed");
  History full(dir / "full" / "history.jsonl", s.as_json(), false);
  const StrengthCalibrationOutcome a = calibrate_strength(s, test_support::small_packing(), full, 2);
  ASSERT_EQ(a.evaluations, s.budget);
  {  // the killed run's file: the settings line, the first evaluation, half of the second
    std::ifstream in(dir / "full" / "history.jsonl");
    std::ofstream killed(dir / "killed" / "history.jsonl");
    std::string line;
    std::getline(in, line);
    killed << line << "\n";
    std::getline(in, line);
    killed << line << "\n";
    std::getline(in, line);
    killed << line.substr(0, line.size() / 2);
  }
  History resumed(dir / "killed" / "history.jsonl", s.as_json(), true);
  ASSERT_EQ(resumed.evaluations().size(), 1u);
  int computed = 0;
  const StrengthCalibrationOutcome b =
      calibrate_strength(s, test_support::small_packing(), resumed, 1, [&](const Evaluation&, const Evaluation&) { ++computed; });
  EXPECT_EQ(computed, s.budget - 1);
  ASSERT_EQ(b.evaluations, s.budget);
  for (int i = 0; i < s.budget; ++i) {
    const Evaluation &x = full.evaluations()[i], &y = resumed.evaluations()[i];
    EXPECT_EQ(x.x, y.x) << i;
    EXPECT_EQ(x.objective, y.objective) << i;
    ASSERT_EQ(x.points.size(), 2u);
    for (int k = 0; k < 2; ++k) EXPECT_EQ(x.points[k].peak_sigma_1, y.points[k].peak_sigma_1);
    EXPECT_GT(x.points[0].peak_sigma_1, 0.0);
  }
  EXPECT_EQ(a.best.index, b.best.index);
  // The proposals are the optimiser's, inside the box.
  for (const Evaluation& e : full.evaluations())
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(e.x[k] >= s.lower[k] && e.x[k] <= s.upper[k]);
  // Another budget is another calibration: its history is refused.
  StrengthCalibrationSettings other = s;
  other.budget = s.budget + 1;
  EXPECT_THROW(History(dir / "full" / "history.jsonl", other.as_json(), true), dem::InputError);
}

}  // namespace

TEST(CalibrationRun, ResumedCalibrationGivesTheUninterruptedHistory) { check_resume(small_calibration()); }

// The NLopt baseline (DIRECT-L) resumes the same way: it is replayed on the history's values.
TEST(CalibrationRun, ResumedNloptBaselineGivesTheUninterruptedHistory) {
  StrengthCalibrationSettings s = small_calibration();
  s.optimizer = "direct-l";
  s.budget = 3;
  check_resume(s);
}
