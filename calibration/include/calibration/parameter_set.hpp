// A calibrated parameter set as a rockdem input file: the specimen it was calibrated on and every
// contact parameter, in the input's keys (units in the names), so that `rockdem run FILE` and
// `verification/paper/reproduce_paper.py --params FILE` use exactly the calibrated model.
#pragma once

#include "dem/parameters.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace calibration {

// Writes the `specimen` and `contact` sections of `p` (every key, shortest exact decimal form)
// after `header`, each line of which becomes a `#` comment. The other sections are left to the
// user's input (test, platens, output); effects are not part of a base calibration.
void write_parameter_set(const std::filesystem::path& file, const dem::Parameters& p, const std::string& header);

// The input overrides of --quick (calibrate, make-dataset, verify --suite measured): the 300-sphere
// 8 x 16 mm specimen of the tests (minutes, not hours), loosened to porosity 0.44 so that the
// smaller cylinder's walls leave it jammed but not crushed (max overlap ~6%).
std::vector<std::string> quick_specimen_overrides();

}  // namespace calibration
