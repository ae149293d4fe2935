// Writes the suite's report: report.json (every case and all inputs, plus the tables behind the
// plots), report.md, and report.html with the plots as inline SVG and one SVG file per plot.
#pragma once

#include "suite.hpp"

#include <string>

namespace verify {

void write_reports(const std::string& dir, const std::string& suite_name, const Suite& suite, const Context& ctx,
                   double wall_s);

}  // namespace verify
