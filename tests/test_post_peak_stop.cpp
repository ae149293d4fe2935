// The rule that ends axial loading after the peak (dem/post_peak_stop.hpp): a drop below the
// fraction of the peak deviator stops the test only once the specimen is damaged and only after
// the stress has stayed down over the strain span; a dip that recovers within it does not.
#include "dem/post_peak_stop.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

// The strain at which a curve of (strain, deviator) rows is stopped (-1: never), peak tracked as
// the laboratory test tracks it (the rule is asked only after the peak).
double stop_strain(const std::vector<std::pair<double, double>>& rows, double fraction, double span, bool damaged = true) {
  double peak = 0.0, e_peak = 0.0, below = -1.0;
  for (const auto& [e, q] : rows) {
    if (q > peak) {
      peak = q;
      e_peak = e;
    }
    if (e > e_peak && dem::passed_peak(e, q, peak, damaged, fraction, span, below)) return e;
  }
  return -1.0;
}

// A rise to 9 at 1e-3 (strain rows every 1e-5), a dip to 6.3 over 3e-5, back up to a peak of
// 30 at 3e-3, then a drop to 15 by 3.2e-3 and a plateau there.
std::vector<std::pair<double, double>> burst_then_peak() {
  std::vector<std::pair<double, double>> c;
  for (int i = 0; i <= 600; ++i) {
    const double e = 1e-5 * i;
    double q;
    if (e <= 1e-3) q = 9e3 * e;
    else if (e <= 1.03e-3) q = 6.3;            // the burst: 70% of 9
    else if (e <= 3e-3) q = 6.3 + (30.0 - 6.3) * (e - 1.03e-3) / (3e-3 - 1.03e-3);
    else if (e <= 3.2e-3) q = 30.0 - 15.0 * (e - 3e-3) / 2e-4;
    else q = 15.0;
    c.emplace_back(e, q);
  }
  return c;
}

}  // namespace

TEST(PostPeakStop, AnEarlyBurstThatRecoversWithinTheSpanDoesNotStopTheTest) {
  auto c = burst_then_peak();
  for (auto& [e, q] : c)
    if (e > 1e-3 && e <= 1.03e-3) q = 6.2;  // below 0.69 x 9 = 6.21 for three rows
  // The rule before stop 26 (span 0): the burst's first row below the fraction stops the test at
  // 1.01e-3, far before the peak.
  EXPECT_NEAR(stop_strain(c, 0.69, 0.0), 1.01e-3, 1e-9);
  // With a span of 2.05e-4 the burst (three rows, 2e-5) is ridden out and the test stops after
  // the true peak: the deviator goes below 0.69 x 30 = 20.7 after 3.124e-3 (first row 3.13e-3)
  // and has stayed there over 2.05e-4 at the row 3.34e-3.
  EXPECT_NEAR(stop_strain(c, 0.69, 2.05e-4), 3.34e-3, 1e-9);
}

TEST(PostPeakStop, ARecoveryAboveTheFractionRestartsTheSpanAndAnUndamagedSpecimenNeverStops) {
  // Below, up again, below: the span counts from the second going-down.
  std::vector<std::pair<double, double>> c = {{0.0, 0.0}, {1e-4, 10.0}, {2e-4, 6.0}, {3e-4, 6.0}, {4e-4, 8.0},
                                              {5e-4, 6.0}, {6e-4, 6.0}, {7e-4, 6.0}, {8e-4, 6.0}};
  EXPECT_NEAR(stop_strain(c, 0.7, 1.5e-4), 7e-4, 1e-12);  // without the restart: 5e-4
  EXPECT_NEAR(stop_strain(c, 0.7, 0.0), 2e-4, 1e-12);
  EXPECT_EQ(stop_strain(c, 0.7, 0.0, false), -1.0);
  EXPECT_EQ(stop_strain(c, 0.0, 0.0), -1.0);  // fraction 0: never
}
