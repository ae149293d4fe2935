// Best-fit strains, the Liao fits and their inversion, and the report's tick marks, against values
// computed by hand.
#include "verification/liao_fit.hpp"
#include "verification/strain_measures.hpp"
#include "verification/svg_plot.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <random>

using namespace verification;

TEST(BestFitStrain, RecoversAnAffineFieldAndIgnoresRotationAndTranslation) {
  Eigen::Matrix3d eps;
  eps << -3e-4, 1e-5, 2e-5, 1e-5, 7e-5, -4e-5, 2e-5, -4e-5, 8e-5;
  const Eigen::Matrix3d spin = Eigen::AngleAxisd(1e-3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() -
                               Eigen::Matrix3d::Identity();
  const Eigen::Vector3d shift(1e-6, -2e-6, 3e-6);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> x, d, l, dl;
  for (int p = 0; p < 50; ++p) {
    x.emplace_back(u(rng), u(rng), u(rng));
    d.push_back(shift + (eps + 0.5 * (spin - spin.transpose())) * x.back());
  }
  for (int c = 0; c + 1 < 50; ++c) {
    l.push_back(x[c + 1] - x[c]);
    dl.push_back(d[c + 1] - d[c]);
  }
  EXPECT_LT((best_fit_strain(x, d) - eps).norm(), 1e-15);
  EXPECT_LT((contact_best_fit_strain(l, dl) - eps).norm(), 1e-15);
}

TEST(BestFitStrain, LeastSquaresOfANoisyFieldIsTheMeanGradient) {
  // Two points per axis at +-1 with displacements u = +-(a) and noise that cancels: by hand the
  // fit is the central difference, eps_zz = (0.3 - (-0.1)) / 2 = 0.2 on the z pair.
  std::vector<Eigen::Vector3d> x = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<Eigen::Vector3d> d(6, Eigen::Vector3d::Zero());
  d[4].z() = 0.3;
  d[5].z() = -0.1;
  const Eigen::Matrix3d e = best_fit_strain(x, d);
  EXPECT_NEAR(e(2, 2), 0.2, 1e-15);
  EXPECT_NEAR(e(0, 0), 0.0, 1e-15);
}

TEST(BestFitStrain, CoplanarPointsAreRefused) {
  std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, d(4, Eigen::Vector3d::Zero());
  EXPECT_THROW(best_fit_strain(x, d), std::invalid_argument);
}

TEST(LiaoFit, RecoversThePaperCoefficientsFromTheirOwnCurve) {
  const std::vector<double> a = {0.0, 0.085, 0.2, 0.4, 0.7, 1.0};
  std::vector<double> e, n;
  for (const double x : a) {
    e.push_back(paper_eq7()(x));
    n.push_back(paper_eq8()(x));
  }
  const RationalFit fe = fit_rational(a, e), fn = fit_rational(a, n);
  EXPECT_TRUE(fe.converged);
  EXPECT_NEAR(fe.form.p0, 2.43 * 0.209, 1e-8);
  EXPECT_NEAR(fe.form.p1, 2.43 * 1.206, 1e-7);
  EXPECT_NEAR(fe.form.p2, 1.735, 1e-7);
  EXPECT_NEAR(fn.form.p2, 4.84, 1e-6);
  EXPECT_LT(fe.rms_residual, 1e-12);
}

TEST(LiaoFit, InvertingThePaperFormsGivesThePaperMicroParameters) {
  // Section 4.1: Eqs 7 and 8 "can be solved ... E_c = 104.7 GPa and K_s/K_n = 0.085" for
  // E = 69 GPa, nu = 0.26. By hand: alpha = (0.3744 - 0.26) / (0.26 * 4.84 + 0.096) = 0.08453,
  // E_c = 69 / (2.43 (0.209 + 1.206 alpha) / (1 + 1.735 alpha)) = 104.6 GPa.
  const LiaoInversion inv = invert_liao(paper_eq7(), paper_eq8(), 69e9, 0.26, 0.0, 1.0);
  ASSERT_TRUE(inv.feasible);
  EXPECT_NEAR(inv.ks_kn, 0.1144 / 1.3544, 1e-4);
  EXPECT_NEAR(inv.E_c * 1e-9, 104.7, 0.2);
}

TEST(LiaoFit, ATargetOutsideTheSweptRangeIsNotInverted) {
  const LiaoInversion inv = invert_liao(paper_eq7(), paper_eq8(), 69e9, 0.40, 0.0, 1.0);
  EXPECT_FALSE(inv.feasible);
  EXPECT_NE(inv.reason.find("outside the swept"), std::string::npos);
  // Held at the end whose nu is nearest 0.40 (alpha = 0: nu = 0.3744), E_c still gives 69 GPa there:
  // E / E_c (0) = 2.43 * 0.209.
  EXPECT_EQ(inv.ks_kn, 0.0);
  EXPECT_NEAR(inv.E_c, 69e9 / (2.43 * 0.209), 1.0);
  EXPECT_THROW(fit_rational({0.0, 0.0, 1.0}, {1.0, 1.0, 2.0}), std::invalid_argument);
}

TEST(SvgPlot, TicksAreRoundNumbersCoveringTheRange) {
  const std::vector<double> t = nice_ticks(0.03, 0.97, 5);
  // raw step 0.94 / 5 = 0.188 -> 0.2: ticks 0.2, 0.4, 0.6, 0.8 (0 and 1 fall outside).
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t.front(), 0.2, 1e-12);
  EXPECT_NEAR(t.back(), 0.8, 1e-12);
  const std::string svg = svg_chart({"t", "x", "y", {{"s <1>", {0, 1}, {0, 1}}}});
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("s &lt;1&gt;"), std::string::npos);
}
