// Section 4.2: the micro strength parameters X = [c, phi, T] that minimise Eq. 9 between the
// target's envelope and the one the model computes on a packing, X in the box [U, V].
// With optimizer "gp" (the default) evaluations come as a space-filling start design, then batches
// the Gaussian-process optimiser proposes (calibration/gp_optimizer.hpp); with "direct-l" or
// "crs2" they come one at a time from NLopt's DIRECT-L or CRS2-LM (the packaged baselines). Which X
// is evaluated k-th depends only on the evaluations before it (and the seed), so a resumed
// calibration replays its history and goes on exactly as an uninterrupted one. It stops when Eq. 9 is within the tolerance (the paper's 5%) or the
// budget of envelopes is spent.
#pragma once

#include "calibration/history.hpp"
#include "calibration/gp_optimizer.hpp"
#include "dem/parameters.hpp"
#include "dem/particles.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace calibration {

struct StrengthCalibrationSettings {
  std::string target;                   // dataset name
  std::vector<double> pressures;        // Pa, the envelope's confinements
  std::vector<double> measured_sigma_1; // Pa, the target's peaks
  Point lower{20e6, 0.0, 5e6};          // c (Pa), phi (rad), T (Pa): the paper's box (Section 4.2)
  Point upper{1000e6, 80.0 * M_PI / 180.0, 100e6};
  int budget = 40;                      // envelopes
  int start_design = 8;                 // space-filling points before the first proposal
  int batch = 2;                        // points proposed at once
  double tolerance = 0.05;              // Eq. 9 value that ends the search
  std::string optimizer = "gp";         // gp | direct-l | crs2
  std::uint64_t seed = 1;
  dem::Parameters base;                 // every other parameter
  std::string packing_fingerprint;      // of the packing the envelopes are computed on
  nlohmann::json extra;                 // what else the settings depend on (input overrides, quick)
  // Everything the history depends on (not the number of jobs: results do not depend on it).
  nlohmann::json as_json() const;
};

struct StrengthCalibrationOutcome {
  Evaluation best;
  int evaluations = 0;
  bool converged = false;  // best objective <= tolerance
};

// Refuses a budget the optimiser cannot work with (the GP needs its start design), before anything
// runs: the program calls it before it writes a file, calibrate_strength again.
void check_budget(int budget, int start_design, const std::string& optimizer);

// The parameters of evaluation point x (c, phi, T) on top of the base set.
dem::Parameters with_strength(const dem::Parameters& base, const Point& x);

// Runs (or resumes, from `history`) the calibration; `jobs` tests at once. `progress` is told each
// evaluation as it finishes, with the best so far.
StrengthCalibrationOutcome calibrate_strength(const StrengthCalibrationSettings& s, const dem::Particles& packing,
                                              History& history, int jobs,
                                              const std::function<void(const Evaluation&, const Evaluation&)>& progress = {},
                                              const JobRanks& ranks = {});

// FNV-1a of a packing's positions and radii: which packing a history belongs to.
std::string packing_fingerprint(const dem::Particles& s);

}  // namespace calibration
