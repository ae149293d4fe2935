// Macro properties read off a stress-strain curve, against curves built by hand.
#include "dem/measurement.hpp"

#include <gtest/gtest.h>

using namespace dem;

namespace {
// Linear elastic E, nu up to `peak` (Pa), sampled every `de` of strain.
std::vector<StressStrainPoint> linear_curve(double E, double nu, double peak, double de) {
  std::vector<StressStrainPoint> c;
  for (double e = 0.0; E * e <= peak * (1 + 1e-12); e += de) c.push_back({e, E * e, nu * e});
  return c;
}
}  // namespace

TEST(MacroProperties, LinearCurveGivesItsModulusAndPoissonRatio) {
  const auto c = linear_curve(70e9, 0.25, 200e6, 1e-5);
  const MacroProperties m = macro_properties(c);
  EXPECT_NEAR(m.E_tangent / 70e9, 1.0, 1e-9);
  EXPECT_NEAR(m.E_secant / 70e9, 1.0, 1e-9);
  EXPECT_NEAR(m.nu, 0.25, 1e-9);
  EXPECT_NEAR(m.peak_stress, c.back().axial_stress, 1.0);
  EXPECT_EQ(m.peak_index, c.size() - 1);
}

TEST(MacroProperties, CrackBurstBeforeThePeakStaysOutOfTheElasticWindow) {
  // Elastic to 57 MPa, a burst drops the stress to 50 MPa with a jump of lateral strain, then
  // reloading at half the stiffness to the peak of 100 MPa: the moduli are those of the first rise.
  const double E = 60e9, nu = 0.2;
  std::vector<StressStrainPoint> c = linear_curve(E, nu, 57e6, 1e-5);
  const StressStrainPoint burst = c.back();
  c.push_back({burst.axial_strain + 1e-5, 50e6, burst.lateral_strain + 5e-4});
  for (int k = 1; k <= 200; ++k) {
    const StressStrainPoint& last = c.back();
    const double s = std::min(100e6, last.axial_stress + 0.5 * E * 1e-5);
    c.push_back({last.axial_strain + 1e-5, s, last.lateral_strain + 3e-6});
    if (s >= 100e6) break;
  }
  const MacroProperties m = macro_properties(c);
  EXPECT_NEAR(m.peak_stress, 100e6, 1.0);
  EXPECT_NEAR(m.E_tangent / E, 1.0, 1e-9);
  EXPECT_NEAR(m.nu, nu, 1e-9);
}

TEST(MacroProperties, LeastSquaresSlopeOfALine) {
  EXPECT_DOUBLE_EQ(least_squares_slope({0, 1, 2, 3}, {1, 3, 5, 7}), 2.0);
  EXPECT_DOUBLE_EQ(least_squares_slope({1, 1}, {0, 5}), 0.0);  // no spread in x
}
