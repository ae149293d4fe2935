// What a calibration reports (DIR/report.md, DIR/report.html with its figures as SVG): the
// computed failure envelope at the best point against the target's (the paper's Fig. 11), the
// optimiser's path (Eq. 9 per evaluation and the best so far), the best parameters and where they
// sit in the box (a best point on a bound says the target may lie outside it), the envelopes used
// against the paper's 95, and the wall time.
#pragma once

#include "calibration/dataset.hpp"
#include "calibration/history.hpp"
#include "calibration/strength_calibration.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace calibration {

// The parameters of `x` that lie within 1% of the box's width from a bound, e.g. "c at its upper
// bound 1000 MPa" (empty: none).
std::vector<std::string> parameters_on_bounds(const StrengthCalibrationSettings& s, const Point& x);

void write_calibration_report(const std::filesystem::path& dir, const StrengthCalibrationSettings& s,
                              const History& history, const StrengthCalibrationOutcome& outcome, double wall_s,
                              int jobs);

}  // namespace calibration
