// A small line/scatter chart as SVG text, for the verification report's HTML page (no plotting
// library on the machine; the report must open in any browser). Axes with round-number ticks, one
// legend entry per series.
#pragma once

#include <string>
#include <vector>

namespace verification {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  bool markers = false;  // points instead of a line
  bool dashed = false;
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
};

std::string svg_chart(const Plot& plot, int width = 560, int height = 380);

// Round-number tick positions covering [lo, hi] with about `target` intervals.
std::vector<double> nice_ticks(double lo, double hi, int target = 5);

}  // namespace verification
