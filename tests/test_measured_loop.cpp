// The measured-data loop's pieces that need no simulation (issue 13): the residual's segments,
// its errors in both coordinates, chi-square and its 95% point, the projection that ranks the
// candidates, the model's pooled scatter, the moduli's evidence on E_c, the add step's search, the candidates' keys in the catalogue, and the dataset format's new fields.
#include "calibration/curve_residual.hpp"
#include "calibration/dataset.hpp"
#include "calibration/effect_candidates.hpp"
#include "calibration/measured_loop.hpp"
#include "calibration/model_scatter.hpp"
#include "calibration/modulus_evidence.hpp"
#include "dem/effects.hpp"
#include "dem/input.hpp"
#include "dem/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

using namespace calibration;

namespace {

// A linear rise sigma_1 = p + E e to q_peak at e_peak, then a linear drop to half of it.
Curve linear_curve(double E, double q_peak, double p, int n) {
  Curve c;
  const double e_peak = q_peak / E;
  for (int i = 0; i <= n; ++i) {
    const double e = e_peak * i / n;
    c.strain.push_back(e);
    c.sigma_1.push_back(p + E * e);
  }
  for (int i = 1; i <= n / 4; ++i) {
    c.strain.push_back(e_peak * (1.0 + 0.1 * i / (n / 4)));
    c.sigma_1.push_back(p + q_peak * (1.0 - 0.5 * i / (n / 4)));
  }
  return c;
}

}  // namespace

TEST(CurveResidual, ExactMatchHasNoResidualAndEverySegmentIsScored) {
  const Curve c = linear_curve(50e9, 200e6, 10e6, 100);
  const CurveResidual r = curve_residual(c, c, 10e6, {1e6, 0.0, {}, 0.0, 0.0, {}});
  for (CurveSegment s : scored_segments) {
    EXPECT_GT(r.segment[static_cast<std::size_t>(s)].points, 0) << segment_name(s);
    EXPECT_NEAR(r.segment[static_cast<std::size_t>(s)].mean, 0.0, 1e-6);
    EXPECT_NEAR(r.segment[static_cast<std::size_t>(s)].chi2, 0.0, 1e-18);
  }
  // Points 0..29 lie below 30% of the peak deviator (q = 2 MPa i), 30..69 in 30-70%, 70..99 above;
  // the peak row itself is the peak, the drop's 25 rows are post-peak.
  EXPECT_EQ(r.segment[0].points, 30);
  EXPECT_EQ(r.segment[1].points, 40);
  EXPECT_EQ(r.segment[2].points, 30);
  EXPECT_EQ(r.post_peak_points, 25);
  EXPECT_EQ(chi_square({r}).segments, 4);
}

TEST(CurveResidual, AnOffsetReadsAsItsSizeOverTheUncertaintyInEverySegment) {
  const Curve computed = linear_curve(50e9, 200e6, 0.0, 100);
  Curve measured = computed;
  for (double& s : measured.sigma_1) s += 5e6;
  const CurveResidual r = curve_residual(measured, computed, 0.0, {2e6, 0.0, {}, 0.0, 0.0, {}});
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.segment[k].mean, 5e6, 1.0);
    EXPECT_NEAR(r.segment[k].chi2, 6.25, 1e-9);  // (5 / 2)^2
  }
  EXPECT_NEAR(chi_square({r}).value, 25.0, 1e-8);
  const std::vector<double> f = residual_features({r});
  ASSERT_EQ(f.size(), 7u);  // the four segments, then three lateral ones (no lateral strain: 0)
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(f[k], 2.5, 1e-9);
  for (std::size_t k = 4; k < 7; ++k) EXPECT_EQ(f[k], 0.0);
}

// The lateral strain, where both curves have it: three more segments (toe, linear, pre-peak by the
// measured deviator), each an offset over its uncertainty, the axial strain's error moved by the
// lateral curve's slope (nu), and the model's lateral scatter added; nothing without a measured
// lateral strain.
TEST(CurveResidual, LateralStrainAddsThreeSegmentsReadLikeTheStress) {
  const double nu = 0.25, u_l = 1e-5, u_e = 4e-5;
  Curve computed = linear_curve(50e9, 200e6, 0.0, 99);
  for (double e : computed.strain) computed.lateral.push_back(nu * e);
  Curve measured = computed;
  for (double& l : measured.lateral) l += 2e-5;
  const CurveResidual r = curve_residual(measured, computed, 0.0, {2e6, 0.0, {}, 0.0, u_l, {}});
  EXPECT_EQ(r.lateral[0].points, 30);
  EXPECT_EQ(r.lateral[1].points, 40);
  EXPECT_EQ(r.lateral[2].points, 29);
  for (const SegmentResidual& l : r.lateral) {
    EXPECT_NEAR(l.mean, 2e-5, 1e-12);
    EXPECT_NEAR(l.chi2, 4.0, 1e-6);  // (2 / 1)^2
  }
  EXPECT_NEAR(r.lateral_rms, 2e-5, 1e-12);
  const ChiSquare c = chi_square({r});
  EXPECT_EQ(c.segments, 7);
  EXPECT_NEAR(c.value, 12.0, 1e-5);  // the stress segments agree exactly
  const std::vector<double> f = residual_features({r});
  ASSERT_EQ(f.size(), 7u);
  for (std::size_t k = 4; k < 7; ++k) EXPECT_NEAR(f[k], 2.0, 1e-6);
  // The axial strain's error through the slope d(lateral)/d(axial) = nu, and the model's scatter.
  const std::vector<double> model(measured.strain.size(), 9e-10);  // (3e-5)^2
  const CurveResidual s = curve_residual(measured, computed, 0.0, {2e6, u_e, {}, 0.0, u_l, model});
  EXPECT_NEAR(s.lateral[1].sd, std::sqrt(u_l * u_l + nu * nu * u_e * u_e + 9e-10), 1e-6 * s.lateral[1].sd);
  // No measured lateral strain, or none computed: the stress segments alone, as before.
  Curve axial_only = measured;
  axial_only.lateral.clear();
  EXPECT_EQ(chi_square({curve_residual(axial_only, computed, 0.0, {2e6, 0.0, {}, 0.0, u_l, {}})}).segments, 4);
  Curve computed_axial = computed;
  computed_axial.lateral.clear();
  EXPECT_EQ(chi_square({curve_residual(measured, computed_axial, 0.0, {2e6, 0.0, {}, 0.0, u_l, {}})}).segments, 4);
  // Refused: a lateral column of another length, no lateral uncertainty, a model variance too short.
  Curve short_lateral = measured;
  short_lateral.lateral.pop_back();
  EXPECT_THROW(curve_residual(short_lateral, computed, 0.0, {2e6, 0.0, {}, 0.0, u_l, {}}), std::invalid_argument);
  EXPECT_THROW(curve_residual(measured, computed, 0.0, {2e6, 0.0, {}, 0.0, 0.0, {}}), std::invalid_argument);
  EXPECT_THROW(curve_residual(measured, computed, 0.0, {2e6, 0.0, {}, 0.0, u_l, {1e-10}}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(sample_lateral(computed, {computed.strain[10]})[0], nu * computed.strain[10]);
  EXPECT_TRUE(std::isnan(sample_lateral(computed_axial, {computed.strain[10]})[0]));
}

TEST(CurveResidual, StrainErrorEntersThroughTheSlopeAndModelScatterAddsToTheVariance) {
  const double E = 50e9, u_s = 1e6, u_e = 1e-4;
  const Curve c = linear_curve(E, 200e6, 0.0, 400);
  const CurveResidual r = curve_residual(c, c, 0.0, {u_s, u_e, {}, 0.0, 0.0, {}});
  // On the straight rise var = u_s^2 + (E u_e)^2: sd = sqrt(1 + 25) MPa (the toe's first points
  // see the chord from the curve's start, still slope E).
  EXPECT_NEAR(r.segment[1].sd, std::sqrt(u_s * u_s + E * E * u_e * u_e), 1e-6 * r.segment[1].sd);
  EXPECT_NEAR(r.segment[3].sd, u_s, 1e-9);  // the peak: stress alone
  const std::vector<double> model_var(c.strain.size(), 9e12);  // (3 MPa)^2
  const CurveResidual m = curve_residual(c, c, 0.0, {u_s, u_e, model_var, 16e12, 0.0, {}});
  EXPECT_NEAR(m.segment[1].sd, std::sqrt(u_s * u_s + E * E * u_e * u_e + 9e12), 1e-6 * m.segment[1].sd);
  EXPECT_NEAR(m.segment[3].sd, std::sqrt(u_s * u_s + 16e12), 1e-3);
}


// The error floor a right model leaves (noise_rms): on a straight rise it is the point's sd in
// closed form, sqrt(u_s^2 + (E u_e)^2 + model variance); a computed curve that is right but for
// noise of that sd leaves an rms at the floor (2000 points: the rms's own sd ~1.6%); one that is
// also 3 sd off everywhere leaves sqrt(1 + 9) times it, which is what an added effect can cut.
TEST(CurveResidual, NoiseFloorIsWhatARightModelLeavesAndAnOffsetRisesAboveIt) {
  const double E = 50e9, u_s = 2e6, u_e = 2e-5, q_peak = 200e6;
  const Curve c = linear_curve(E, q_peak, 0.0, 2000);
  const std::vector<double> model_var(c.strain.size(), 1e12);
  const double sd = std::sqrt(u_s * u_s + E * E * u_e * u_e + 1e12);
  const CurveResidual exact = curve_residual(c, c, 0.0, {u_s, u_e, model_var, 0.0, 0.0, {}});
  // To 2e-4: the last ten points before the peak see a slope read over the peak (the strain's error
  // window spans ten rows), lower than E.
  EXPECT_NEAR(exact.noise_rms, sd, 2e-4 * sd);
  EXPECT_NEAR(exact.noise_rms_relative, sd / q_peak, 2e-4 * sd / q_peak);
  dem::Random rng(11);
  Curve noisy = c, off = c;
  for (std::size_t i = 0; i < c.sigma_1.size(); ++i) {
    const double n = sd * rng.normal();
    noisy.sigma_1[i] += n;
    off.sigma_1[i] += n + 3.0 * sd;
  }
  // The peak of a noisy curve moves: compare the points before the computed curve's peak row.
  const CurveResidual r = curve_residual(noisy, c, 0.0, {u_s, u_e, model_var, 0.0, 0.0, {}});
  EXPECT_NEAR(r.rms / r.noise_rms, 1.0, 0.05);
  const CurveResidual o = curve_residual(off, c, 0.0, {u_s, u_e, model_var, 0.0, 0.0, {}});
  EXPECT_NEAR(o.rms / o.noise_rms, std::sqrt(10.0), 0.05 * std::sqrt(10.0));
}
TEST(CurveResidual, RefusesWhatItCannotCompare) {
  const Curve c = linear_curve(50e9, 200e6, 0.0, 10);
  Curve back = c;
  std::swap(back.strain[3], back.strain[4]);
  EXPECT_THROW(curve_residual(c, back, 0.0, {1e6, 0.0, {}, 0.0, 0.0, {}}), std::invalid_argument);
  EXPECT_THROW(curve_residual(c, c, 0.0, {0.0, 0.0, {}, 0.0, 0.0, {}}), std::invalid_argument);
  EXPECT_THROW(curve_residual(c, c, 0.0, {1e6, 0.0, {1.0, 2.0}, 0.0, 0.0, {}}), std::invalid_argument);
}

TEST(CurveResidual, SampledCurveIsLinearBetweenRowsAndNanOutside) {
  const Curve c{{0.0, 1e-3, 2e-3}, {0.0, 50e6, 60e6}, {}};
  const std::vector<double> v = sample_curve(c, {5e-4, 1.5e-3, 3e-3, -1e-4});
  EXPECT_NEAR(v[0], 25e6, 1e-6);
  EXPECT_NEAR(v[1], 55e6, 1e-6);
  EXPECT_TRUE(std::isnan(v[2]));
  EXPECT_TRUE(std::isnan(v[3]));
}

// Realizations whose deviator is the measured one times (1 + eps_r): their relative variance is
// var(eps) at every point and at the peak. Two tests with eps of sd s and 2s on the same deviators
// pool to (s^2 + 4 s^2) / 2, and each point's variance is twice that times its deviator squared.
TEST(ModelScatter, PoolsTheRelativeVarianceOverTestsAndCountsBothSpecimens) {
  const std::vector<double> p{0.0, 10e6};
  // 99 intervals: no point on a segment's boundary, where rounding would choose its segment.
  const std::vector<Curve> measured{linear_curve(50e9, 200e6, p[0], 99), linear_curve(50e9, 200e6, p[1], 99)};
  const std::vector<double> eps{0.01, -0.01, 0.02, -0.02};
  const double var_eps = (2 * 1e-4 + 2 * 4e-4) / 3.0;  // sample variance of eps (its mean is 0)
  std::vector<std::vector<Curve>> realizations;
  for (double e : eps) {
    std::vector<Curve> r;
    for (std::size_t k = 0; k < 2; ++k) {
      Curve c = measured[k];
      for (double& s : c.sigma_1) s = p[k] + (1.0 + (k + 1) * e) * (s - p[k]);
      r.push_back(c);
    }
    realizations.push_back(r);
  }
  const ModelScatter m = pooled_model_scatter(measured, p, realizations);
  const double pooled = (var_eps + 4.0 * var_eps) / 2.0;
  EXPECT_EQ(m.realizations, 4);
  for (double r : m.relative_variance) EXPECT_NEAR(r, pooled, 1e-9 * pooled);  // every segment and the peak
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(m.point_variance[k].size(), measured[k].strain.size());
    const std::size_t i = 60;  // q = 0.61 q_peak, the linear segment
    const double q = measured[k].sigma_1[i] - p[k];
    EXPECT_NEAR(m.point_variance[k][i], 2.0 * pooled * q * q, 1e-9 * pooled * q * q);
    EXPECT_NEAR(m.peak_variance[k], 2.0 * pooled * 200e6 * 200e6, 1e-6 * pooled * 200e6 * 200e6);
  }
  EXPECT_NEAR(pooled_model_scatter(measured, p, realizations, 1.0).peak_variance[0], pooled * 200e6 * 200e6,
              1e-6 * pooled * 200e6 * 200e6);
  const SampleMoments e = sample_moments({1.0, NAN, 3.0});  // a run without a modulus is skipped
  EXPECT_DOUBLE_EQ(e.mean, 2.0);
  EXPECT_DOUBLE_EQ(e.variance, 2.0);
  EXPECT_TRUE(std::isnan(sample_moments({1.0, NAN}).variance));
  EXPECT_THROW(pooled_model_scatter(measured, p, {realizations[0]}), std::invalid_argument);
  EXPECT_THROW(pooled_model_scatter(measured, {0.0}, realizations), std::invalid_argument);
  EXPECT_TRUE(m.lateral_point_variance.empty());  // no lateral strain anywhere
}

// The lateral strain's scatter pools the same way, relative to the realizations' mean lateral
// strain, for the tests whose measured curve has one.
TEST(ModelScatter, PoolsTheLateralStrainRelativeToItsMean) {
  const std::vector<double> p{0.0, 10e6};
  std::vector<Curve> measured{linear_curve(50e9, 200e6, p[0], 99), linear_curve(50e9, 200e6, p[1], 99)};
  for (double e : measured[0].strain) measured[0].lateral.push_back(0.2 * e);  // test 1: no lateral gauge
  const std::vector<double> eps{0.01, -0.01, 0.03, -0.03};
  const double var_eps = (2 * 1e-4 + 2 * 9e-4) / 3.0;
  std::vector<std::vector<Curve>> realizations;
  for (double e : eps) {
    std::vector<Curve> r;
    for (std::size_t k = 0; k < 2; ++k) {
      Curve c = measured[k];
      c.lateral.clear();
      for (double x : c.strain) c.lateral.push_back(0.2 * (1.0 + e) * x);
      r.push_back(c);
    }
    realizations.push_back(r);
  }
  const ModelScatter m = pooled_model_scatter(measured, p, realizations);
  for (double r : m.lateral_relative_variance) EXPECT_NEAR(r, var_eps, 1e-9 * var_eps);
  ASSERT_EQ(m.lateral_point_variance.size(), 2u);
  ASSERT_EQ(m.lateral_point_variance[0].size(), measured[0].strain.size());
  EXPECT_TRUE(m.lateral_point_variance[1].empty());
  const double l = 0.2 * measured[0].strain[60];
  EXPECT_NEAR(m.lateral_point_variance[0][60], 2.0 * var_eps * l * l, 1e-9 * var_eps * l * l);
}

// A computed curve weaker than the measured one is read over the same fractions of its own peak: a
// rise straight at 50 GPa to 160 MPa of deviator, then at 10 GPa to its peak at 200 MPa, against a
// measured peak of 400 MPa. Over 30-70% of 400 MPa (120-280) it reads the bend (~23 GPa); over
// 30-70% of its own 200 MPa (60-140) its stiffness, 50 GPa. Stronger than the measured curve, it
// is read over the measured window as curve_modulus reads it.
TEST(ModulusEvidence, AWeakerComputedCurveIsReadBelowItsOwnPeak) {
  std::vector<double> e, s;
  const double p = 10e6;
  for (int i = 0; i <= 200; ++i) {
    const double q = 1e6 * i;
    e.push_back(q <= 160e6 ? q / 50e9 : 160e6 / 50e9 + (q - 160e6) / 10e9);
    s.push_back(q + p);
  }
  e.push_back(e.back() + 1e-4);  // past the peak
  s.push_back(p + 150e6);
  const double measured_window = curve_modulus(e, s, p, 0.3, 0.7, 400e6).E;
  EXPECT_LT(measured_window, 30e9);
  EXPECT_NEAR(computed_curve_modulus(e, s, p, 0.3, 0.7, 400e6).E, 50e9, 1e-6 * 50e9);
  EXPECT_EQ(computed_curve_modulus(e, s, p, 0.3, 0.7, 150e6).E, curve_modulus(e, s, p, 0.3, 0.7, 150e6).E);
  EXPECT_TRUE(std::isnan(computed_curve_modulus({}, {}, p, 0.3, 0.7, 400e6).E));
}

// A curve's modulus over a window of its peak deviator is its slope, with no error on a straight
// line and the textbook standard error on a line with alternating residuals; readings combine by
// inverse variance; ln E's variance is the sample variance of the logs.
TEST(ModulusEvidence, SlopeOverTheWindowAndInverseVarianceMean) {
  const Curve c = linear_curve(50e9, 200e6, 10e6, 99);
  const CurveModulus m = curve_modulus(c.strain, c.sigma_1, 10e6, 0.3, 0.7);
  EXPECT_NEAR(m.E, 50e9, 1e-6 * 50e9);
  EXPECT_NEAR(m.relative_se, 0.0, 1e-9);
  // Over the window of a higher peak (400 MPa: 120-280 MPa) only the rise's points above 120 MPa count.
  EXPECT_NEAR(curve_modulus(c.strain, c.sigma_1, 10e6, 0.3, 0.7, 400e6).E, 50e9, 1e-6 * 50e9);
  // x = 0..3, y = 2x +- 1 alternating: slope 1.6 (by least squares), residuals give se^2 = sse/(n-2)/sxx.
  const std::vector<double> x{0.0, 1.0, 2.0, 3.0, 3.5}, y{1.0, 1.0, 5.0, 5.0, 6.0};  // the last row is the peak, not in the rise
  const CurveModulus a = curve_modulus(x, y, 0.0, 0.0, 1.0);
  EXPECT_NEAR(a.E, 1.6, 1e-12);
  EXPECT_NEAR(a.relative_se, std::sqrt(3.2 / 2.0 / 5.0) / 1.6, 1e-12);
  EXPECT_TRUE(std::isnan(curve_modulus({0.0, 1.0}, {0.0, 1.0}, 0.0, 0.0, 1.0).E));  // the peak's own row is not in the rise
  const ModulusStep s = combine_modulus_readings({{0.1, 0.01}, {0.4, 0.04}, {NAN, 0.01}, {1.0, 0.0}});
  EXPECT_NEAR(s.log_step, (0.1 / 0.01 + 0.4 / 0.04) / (1 / 0.01 + 1 / 0.04), 1e-12);
  EXPECT_NEAR(s.sd, std::sqrt(1.0 / (1 / 0.01 + 1 / 0.04)), 1e-12);
  EXPECT_EQ(combine_modulus_readings({}).log_step, 0.0);
  EXPECT_TRUE(std::isinf(combine_modulus_readings({{0.3, NAN}}).sd));
  EXPECT_NEAR(log_moments({std::exp(1.0), std::exp(3.0), -1.0, NAN}).variance, 2.0, 1e-12);
  EXPECT_EQ(log_moments({std::exp(1.0), std::exp(3.0), -1.0, NAN}).dof(), 1.0);  // the two usable readings
  EXPECT_TRUE(std::isnan(log_moments({2.0}).variance));
}

// The laboratory nu's term: its difference from the gauge nu over the model's scatter counted for
// both specimens. A dilating specimen's reading above 0.5 is a reading (the laboratory reads nu the
// same way); NaN, a gauge that read no modulus, is none.
TEST(ModulusEvidence, LaboratoryPoissonRatioIsReadOverBothSpecimensScatter) {
  EXPECT_NEAR(poisson_ratio_moments({0.20, 0.30, NAN}).variance, 0.005, 1e-15);
  EXPECT_EQ(poisson_ratio_moments({0.20, 0.30, NAN, 0.9}).dof(), 2.0);
  EXPECT_NEAR(poisson_ratio_moments({0.5, 0.7}).variance, 0.02, 1e-15);
  EXPECT_TRUE(std::isnan(poisson_ratio_moments({0.25, NAN}).variance));
  EXPECT_NEAR(laboratory_poisson_z(0.26, 0.22, 4e-4, 2.0), 0.04 / std::sqrt(8e-4), 1e-12);
  EXPECT_NEAR(laboratory_poisson_z(0.20, 0.25, 1e-4, 1.0), -5.0, 1e-12);
  EXPECT_NEAR(laboratory_poisson_z(0.26, 0.66, 0.02, 2.0), -2.0, 1e-12);  // a dilating specimen
  EXPECT_TRUE(std::isnan(laboratory_poisson_z(0.26, NAN, 4e-4, 2.0)));   // no gauge reading
  EXPECT_TRUE(std::isnan(laboratory_poisson_z(NAN, 0.22, 4e-4, 2.0)));   // no laboratory nu
  EXPECT_TRUE(std::isnan(laboratory_poisson_z(0.26, 0.22, 0.0, 2.0)));   // no scatter measured
}

// A reading over a sd estimated with few degrees of freedom is a Student t: its normal score has
// the t's tail probability (the tables' 95% points: 2.353 at 3 dof and 12.706 at 1 dof two-sided,
// 1.645 and 1.960 in the normal), keeps its sign, and is t itself with the sd known. Drawn as four
// realizations give it (3 dof), its square averages 1, a chi-square term of one degree of freedom,
// where t's own square averages 3 (nu / (nu - 2)) and once in a hundred draws exceeds 34.
TEST(ModulusEvidence, ReadingOverAFewRealizationsSdCountsAsItsNormalScore) {
  EXPECT_NEAR(normal_score_of_t(2.353363, 3.0), 1.644854, 1e-5);
  EXPECT_NEAR(normal_score_of_t(-12.7062, 1.0), -1.959964, 1e-5);
  EXPECT_EQ(normal_score_of_t(3.7, INFINITY), 3.7);
  EXPECT_NEAR(normal_score_of_t(3.7, 1e7), 3.7, 1e-5);
  EXPECT_EQ(normal_score_of_t(0.0, 3.0), 0.0);
  EXPECT_GT(normal_score_of_t(1e200, 3.0), 30.0);  // the floor of the tail: finite
  EXPECT_TRUE(std::isnan(normal_score_of_t(NAN, 3.0)));
  EXPECT_TRUE(std::isnan(normal_score_of_t(1.0, 0.5)));  // no sd from one realization
  std::mt19937_64 rng(7);
  std::student_t_distribution<double> t3(3.0);
  double z2 = 0.0, t2_above = 0.0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double t = t3(rng);
    const double z = normal_score_of_t(t, 3.0);
    EXPECT_LE(std::abs(z), std::abs(t));
    z2 += z * z;
    t2_above += t * t > 34.0 ? 1.0 : 0.0;
  }
  EXPECT_NEAR(z2 / n, 1.0, 0.03);  // sd of the mean of a chi-square(1): sqrt(2 / n) = 0.007
  EXPECT_NEAR(t2_above / n, 0.01, 0.002);
}

// The add step's search brackets the least chi2 before it refines it: on chi2 = 100 (u - 0.3)^2
// from u = 0 and 0.2 it steps outward by the distance to the next (0.2); with the minimum
// bracketed the parabola's vertex is 0.3 exactly, then the middles beside the best, the wider side
// first; a best at the range's bound is refined towards its neighbour, a step beyond it clamped.
TEST(NextSearchValues, BracketsThenTakesTheParabolasVertex) {
  auto chi2 = [](double u) { return 100.0 * (u - 0.3) * (u - 0.3); };
  std::vector<std::pair<double, double>> tried{{0.0, chi2(0.0)}, {0.2, chi2(0.2)}};
  std::vector<double> next = next_search_values(tried, 0.0, 0.6, 0.03);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_NEAR(next[0], 0.4, 1e-12);
  tried.emplace_back(0.5, chi2(0.5));
  next = next_search_values(tried, 0.0, 0.6, 0.03);
  ASSERT_EQ(next.size(), 3u);
  EXPECT_NEAR(next[0], 0.3, 1e-12);   // the vertex
  EXPECT_NEAR(next[1], 0.35, 1e-12);  // the middle of the wider side (0.2 to 0.5)
  EXPECT_NEAR(next[2], 0.1, 1e-12);
  // Points close together at one end: the outward step is half the span tried, not their spacing.
  next = next_search_values({{0.0, 9.0}, {0.18, 2.0}, {0.2, 1.0}}, 0.0, 0.6, 0.03);
  EXPECT_NEAR(next[0], 0.3, 1e-12);
  // The least chi2 at the lower bound: the middle towards its neighbour.
  next = next_search_values({{0.0, 1.0}, {0.2, 2.0}}, 0.0, 0.6, 0.03);
  ASSERT_EQ(next.size(), 2u);
  EXPECT_NEAR(next[0], 0.1, 1e-12);
  // A step beyond the range is clamped to its bound.
  next = next_search_values({{0.3, 2.0}, {0.5, 1.0}}, 0.0, 0.6, 0.03);
  EXPECT_NEAR(next[0], 0.6, 1e-12);
  EXPECT_THROW(next_search_values({}, 0.0, 1.0, 0.1), std::invalid_argument);
}

// chi2 is noisy: a neighbour of the least whose chi2 stands less than the wall above it closes
// nothing, and the search steps outward past it (the blind compliance case of stop 27: the probe
// 0.3 at 61.9, 0.38 at 79.5, the base's chi2 sd 15: with a wall of 30 the next value is 0.57, past
// the planted 0.5, where a wall of 0 refined between 0.23 and 0.38). A value standing above the
// wall anywhere on a side closes it; both sides open: towards the lower neighbour.
TEST(NextSearchValues, ANeighbourWithinTheNoiseOfTheLeastIsNoWall) {
  const std::vector<std::pair<double, double>> tried{{0.0, 212.4}, {0.3, 61.9}, {0.38, 79.5}};
  std::vector<double> next = next_search_values(tried, 0.0, 1.0, 0.05, 30.0);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_NEAR(next[0], 0.38 + 0.19, 1e-12);  // half the span tried
  next = next_search_values(tried, 0.0, 1.0, 0.05, 0.0);
  ASSERT_EQ(next.size(), 3u);  // bracketed: the vertex (0.28) and the two middles
  EXPECT_NEAR(next[1], 0.15, 1e-12);
  EXPECT_NEAR(next[2], 0.34, 1e-12);
  next = next_search_values({{0.2, 10.0}, {0.3, 5.0}, {0.4, 8.0}}, 0.0, 1.0, 0.05, 10.0);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_NEAR(next[0], 0.5, 1e-12);  // both open; 8 < 10 above
  next = next_search_values({{0.1, 50.0}, {0.2, 10.0}, {0.3, 5.0}, {0.4, 8.0}, {0.6, 40.0}}, 0.0, 1.0, 0.05, 10.0);
  ASSERT_EQ(next.size(), 3u);  // closed by 0.1 and 0.6: refined beside the least
  EXPECT_NEAR(next[1], 0.35, 1e-12);
  EXPECT_NEAR(next[2], 0.25, 1e-12);
  // An open side at the range's bound is closed by it.
  next = next_search_values({{0.0, 9.0}, {0.5, 5.0}, {1.0, 6.0}}, 0.0, 1.0, 0.05, 10.0);
  ASSERT_EQ(next.size(), 3u);
  EXPECT_THROW(next_search_values(tried, 0.0, 1.0, 0.05, -1.0), std::invalid_argument);
}

// The values a search tries on u in [0, 1] as the loop's add step tries them: the effect off at
// u = 0, a random probe in [0.2, 0.8], then up to four values by next_search_values (least step
// 0.05, wall `wall`), each not within 0.025 of one tried; (u, chi2(u)).
template <class Chi2>
std::vector<std::pair<double, double>> searched_as_the_loop_searches(Chi2& chi2, dem::Random& rng, double wall) {
  std::vector<std::pair<double, double>> tried{{0.0, chi2(0.0)}};
  const double probe = rng.uniform(0.2, 0.8);
  tried.emplace_back(probe, chi2(probe));
  for (int k = 0; k < 4; ++k) {
    bool added = false;
    for (double u : next_search_values(tried, 0.0, 1.0, 0.05, wall)) {
      if (std::any_of(tried.begin(), tried.end(), [&](const auto& t) { return std::abs(t.first - u) < 0.025; })) continue;
      tried.emplace_back(u, chi2(u));
      added = true;
      break;
    }
    if (!added) break;
  }
  return tried;
}

// The sd of a searched value, on a noisy parabola chi2 = C/2 (u - u0)^2 + noise, searched as the
// loop searches (the effect off at u = 0 and the probe tried, then four values by
// next_search_values, least step 0.05): u0 moves between datasets by the data's noise (sd
// sqrt(2 / C)) and every value tried is a realization with chi2 noise of sd s. With s = 0 the
// curvature's sd covers the chosen value's error at one sd as often as a normal error (68%);
// with s = 4 (the loop's 300-sphere specimens) the curvature alone covers it far less often,
// and fitted_value_sd restores the coverage.
TEST(FittedValueSd, CoversTheChosenValuesErrorWhenChi2ItselfScatters) {
  auto coverage = [](double C, double s, bool widened) {
    dem::Random rng(7);
    int covered = 0, bounded = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      const double u0 = 0.5 + std::sqrt(2.0 / C) * rng.normal();
      auto chi2 = [&](double u) { return 0.5 * C * (u - u0) * (u - u0) + s * rng.normal(); };
      std::vector<std::pair<double, double>> tried = searched_as_the_loop_searches(chi2, rng, 0.0);
      const auto best = *std::min_element(tried.begin(), tried.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
      const double sd = widened ? fitted_value_sd(tried, s) : curvature_sd(tried);
      if (!std::isfinite(sd)) continue;
      ++bounded;
      covered += std::abs(best.first - 0.5) < sd;
    }
    EXPECT_GT(bounded, 2700);
    return static_cast<double>(covered) / bounded;
  };
  const double exact_800 = coverage(800.0, 0.0, true), exact_3000 = coverage(3000.0, 0.0, true);
  const double curvature = coverage(800.0, 4.0, false), widened = coverage(800.0, 4.0, true);
  std::printf("coverage at one sd: s = 0: %.3f (C 800), %.3f (C 3000); s = 4, C 800: curvature %.3f, widened %.3f\n", exact_800,
              exact_3000, curvature, widened);
  EXPECT_NEAR(exact_800, 0.68, 0.04);
  EXPECT_NEAR(exact_3000, 0.68, 0.04);
  EXPECT_LT(curvature, 0.5);
  EXPECT_GT(widened, 0.6);
  EXPECT_LT(widened, 0.85);
  EXPECT_NEAR(fitted_value_sd({{0.0, 9.0}, {0.5, 1.0}, {1.0, 9.0}}, 3.0), 2.0 * curvature_sd({{0.0, 9.0}, {0.5, 1.0}, {1.0, 9.0}}), 1e-12);
  EXPECT_NEAR(curvature_sd({{0.0, 9.0}, {0.5, 1.0}, {1.0, 9.0}}), std::sqrt(2.0 / 64.0), 1e-12);  // C = 64
  EXPECT_TRUE(std::isnan(curvature_sd({{0.0, 1.0}, {0.5, 2.0}})));  // the best at an end: not bounded
  EXPECT_THROW(fitted_value_sd({{0.0, 1.0}}, -1.0), std::invalid_argument);
}

// The value a search reports, on the noisy parabola above (u0 = 0.5 + the data's noise, chi2
// noise of sd s at every value tried, searched as the loop searches, wall 2 s), and on the same
// with chi2 growing linearly past a knee |u - u0| = 0.1: the vertex of parabola_minimum (where it
// has one; the least chi2 elsewhere) errs less than the least chi2 once chi2 scatters (s >= 2),
// by 4-14% at s = 4 and 9 (the loop's 300-sphere specimens), and at most 11% more at s = 0; the
// vertex is run (the loop does), and fitted_value_sd covers its error at one sd 54-92% of the time.
TEST(ParabolaMinimum, ErrsLessThanTheLeastChi2WhenChi2Scatters) {
  struct Errors {
    double least = 0.0, parabola = 0.0;
    int covered = 0, bounded = 0;
  };
  auto rms_error = [](double C, double s, double knee) {
    dem::Random rng(11);
    Errors e;
    const int trials = 3000;
    for (int trial = 0; trial < trials; ++trial) {
      const double u0 = 0.5 + std::sqrt(2.0 / C) * rng.normal();
      auto chi2 = [&](double u) {
        const double d = std::abs(u - u0);
        return (d < knee ? 0.5 * C * d * d : 0.5 * C * knee * (2.0 * d - knee)) + s * rng.normal();
      };
      std::vector<std::pair<double, double>> tried = searched_as_the_loop_searches(chi2, rng, 2.0 * s);
      const double least = std::min_element(tried.begin(), tried.end(), [](const auto& x, const auto& y) { return x.second < y.second; })->first;
      double v = least;
      if (const std::optional<double> p = parabola_minimum(tried)) {  // tried too, as the loop does
        v = *p;
        if (std::none_of(tried.begin(), tried.end(), [&](const auto& t) { return std::abs(t.first - v) < 0.025; })) tried.emplace_back(v, chi2(v));
      }
      e.least += (least - 0.5) * (least - 0.5) / trials;
      e.parabola += (v - 0.5) * (v - 0.5) / trials;
      const double sd = fitted_value_sd(tried, s);
      if (std::isfinite(sd)) {
        ++e.bounded;
        e.covered += std::abs(v - 0.5) < sd;
      }
    }
    return Errors{std::sqrt(e.least), std::sqrt(e.parabola), e.covered, e.bounded};
  };
  for (double C : {800.0, 3000.0})
    for (double knee : {static_cast<double>(INFINITY), 0.1}) {
      for (double s : {2.0, 4.0, 9.0}) {
        const Errors e = rms_error(C, s, knee);
        std::printf("C %.0f, knee %.2f, s %.0f: rms error of the least chi2 %.4f, of the parabola %.4f; fitted_value_sd covers %.2f\n", C, knee,
                    s, e.least, e.parabola, static_cast<double>(e.covered) / e.bounded);
        EXPECT_LT(e.parabola, (s >= 4.0 ? 0.97 : 1.0) * e.least) << "C " << C << " knee " << knee << " s " << s;
        EXPECT_GT(static_cast<double>(e.covered) / e.bounded, 0.5) << "C " << C << " knee " << knee << " s " << s;
      }
      const Errors exact = rms_error(C, 0.0, knee);
      std::printf("C %.0f, knee %.2f, s 0: rms error of the least chi2 %.4f, of the parabola %.4f\n", C, knee, exact.least, exact.parabola);
      EXPECT_LT(exact.parabola, 1.12 * exact.least);
    }
  // Exact on a parabola; nothing without a neighbour on each side, four points or positive curvature.
  const auto v = parabola_minimum({{0.0, 16.0}, {0.2, 4.0}, {0.5, 1.0}, {0.7, 9.0}, {1.0, 36.0}});  // (10 u - 4)^2
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(*v, 0.4, 1e-12);
  EXPECT_FALSE(parabola_minimum({{0.0, 1.0}, {0.2, 4.0}, {0.5, 9.0}, {0.7, 16.0}}).has_value());
  EXPECT_FALSE(parabola_minimum({{0.0, 4.0}, {0.5, 1.0}, {1.0, 4.0}}).has_value());
  EXPECT_FALSE(parabola_minimum({{0.0, 1.0}, {0.2, 0.0}, {0.5, 5.0}, {0.7, 0.5}}).has_value());
}

// The interval a search cannot tell from its chosen value: every value tried at or below the
// threshold, each end carried linearly to the threshold towards the next value beyond it; an end
// with nothing beyond it rising above the threshold is open. Blind case06's own search (end
// friction 0.5, stop 30; chi2 on the fit tests, threshold 15.0 + 1 + 1.41, the mean of its
// realizations' chi2 at the chosen 0.316 and their sd) spans 0.26 to the range's bound 0.6.
TEST(ProfileInterval, SpansTheValuesWithinTheThresholdAndCrossesLinearlyBeyond) {
  const std::vector<std::pair<double, double>> tried{{0.8, 9.0}, {0.0, 10.0}, {0.4, 1.0}, {0.2, 4.0}, {0.6, 2.0}};
  const ProfileInterval p = profile_interval(tried, 0.4, 3.0);
  EXPECT_NEAR(p.lo, 0.4 - 0.2 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(p.hi, 0.6 + 0.2 * 1.0 / 7.0, 1e-12);
  EXPECT_FALSE(p.lo_open || p.hi_open);
  const ProfileInterval wide = profile_interval(tried, 0.4, 9.5);  // only 0.0 (10) above it
  EXPECT_NEAR(wide.lo, 0.2 - 0.2 * 5.5 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(wide.hi, 0.8);
  EXPECT_TRUE(wide.hi_open);
  EXPECT_FALSE(wide.lo_open);
  // The chosen value above the threshold is an end of its own.
  const ProfileInterval alone = profile_interval(tried, 0.8, 0.5);
  EXPECT_DOUBLE_EQ(alone.lo, 0.8);
  EXPECT_DOUBLE_EQ(alone.hi, 0.8);
  EXPECT_THROW(profile_interval(tried, 0.5, 3.0), std::invalid_argument);
  const std::vector<std::pair<double, double>> case06{{0.0, 74.51}, {0.3, 9.253}, {0.3164, 15.17}, {0.4188, 15.95}, {0.6, 16.82}};
  const ProfileInterval c = profile_interval(case06, 0.3164, 15.0 + 1.0 + 1.413);
  EXPECT_NEAR(c.lo, 0.3 - 0.3 * (17.413 - 9.253) / (74.51 - 9.253), 1e-9);
  EXPECT_DOUBLE_EQ(c.hi, 0.6);
  EXPECT_TRUE(c.hi_open);
  EXPECT_NEAR(searched_value_sd(case06, 0.3164, 15.0, 1.413), 0.5 * (c.hi - c.lo), 1e-12);
  EXPECT_LT(fitted_value_sd(case06, 1.413), 0.05);  // the curvature through the lucky 9.25
}

// The sd the loop states, on chi2 = C/2 d^2 + noise of sd s, searched as the loop searches (wall
// 2 s; the parabola's vertex run when s >= 1 and the value tried nearest it chosen; chi2 expected
// there from the mean of four realizations), the truth at 0.5 and chi2's least at u0 = 0.5 + the
// data's noise (sd sqrt(2 / C)), d = |u - u0| on a parabola. Where chi2 saturates (d = max(0,
// u0 - 0.2 - u): every value above u0 - 0.2 fits as well, blind case06's end friction) or is flat
// about u0 (d = max(0, |u - u0| - 0.15)), the curvature's sd covers the truth at one sd in 27% and
// 60% of the datasets, searched_value_sd in 55% and 82% (seed 13, 3000 datasets: the values are
// deterministic; the bounds leave 0.05-0.08 of margin); on a parabola it keeps the coverage of
// fitted_value_sd at s = 0 (69%) and widens it at s = 4 from 71% to 82%: no wider than about 1.4
// sd there.
TEST(SearchedValueSd, CoversAValueOnAFlatProfileWhereTheCurvatureDoesNot) {
  enum class Shape { parabola, flat, saturating };
  auto coverage = [](double C, double s, Shape shape, bool profile) {
    dem::Random rng(13);
    int covered = 0, bounded = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      const double u0 = 0.5 + std::sqrt(2.0 / C) * rng.normal();
      auto chi2 = [&](double u) {
        const double d = shape == Shape::parabola ? std::abs(u - u0)
                         : shape == Shape::flat   ? std::max(0.0, std::abs(u - u0) - 0.15)
                                                  : std::max(0.0, u0 - 0.2 - u);
        return 0.5 * C * d * d + s * rng.normal();
      };
      std::vector<std::pair<double, double>> tried = searched_as_the_loop_searches(chi2, rng, 2.0 * s);
      auto nearest = [&](double v) {
        return *std::min_element(tried.begin(), tried.end(), [&](const auto& x, const auto& y) { return std::abs(x.first - v) < std::abs(y.first - v); });
      };
      std::pair<double, double> chosen = *std::min_element(tried.begin(), tried.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
      if (const std::optional<double> p = s >= 1.0 ? parabola_minimum(tried) : std::nullopt) {
        if (std::abs(nearest(*p).first - *p) >= 0.025) tried.emplace_back(*p, chi2(*p));
        chosen = nearest(*p);
      }
      double reference = chosen.second;
      for (int k = 0; k < 3; ++k) reference += chi2(chosen.first);
      reference /= 4.0;
      const double sd = profile ? searched_value_sd(tried, chosen.first, reference, s) : fitted_value_sd(tried, s);
      if (!std::isfinite(sd)) continue;
      ++bounded;
      covered += std::abs(chosen.first - 0.5) < sd;
    }
    EXPECT_GT(bounded, 2000);
    return static_cast<double>(covered) / bounded;
  };
  const double saturating_curvature = coverage(800.0, 1.5, Shape::saturating, false);
  const double saturating_profile = coverage(800.0, 1.5, Shape::saturating, true);
  const double flat_curvature = coverage(800.0, 1.5, Shape::flat, false), flat_profile = coverage(800.0, 1.5, Shape::flat, true);
  const double parabola_0 = coverage(800.0, 0.0, Shape::parabola, true), parabola_4 = coverage(800.0, 4.0, Shape::parabola, true);
  std::printf("coverage at one sd, s 1.5: saturating: curvature %.3f, profile %.3f; flat: curvature %.3f, profile %.3f; "
              "parabola, profile: s 0 %.3f (curvature %.3f), s 4 %.3f (curvature %.3f)\n",
              saturating_curvature, saturating_profile, flat_curvature, flat_profile, parabola_0, coverage(800.0, 0.0, Shape::parabola, false),
              parabola_4, coverage(800.0, 4.0, Shape::parabola, false));
  EXPECT_LT(saturating_curvature, 0.35);
  EXPECT_GT(saturating_profile, 0.5);
  EXPECT_LT(flat_curvature, 0.65);
  EXPECT_GT(flat_profile, 0.75);
  EXPECT_NEAR(parabola_0, 0.68, 0.06);
  EXPECT_LT(parabola_4, 0.88);
}

// A candidate is judged against the best of the null runs, not the base run: one that beats the
// base run (chi2 30) but not the best base realization (22) by ln 12 = 2.48 is not accepted, nor one
// whose held-out tests are worse than the null's best; one that beats both is, and is within the
// noise only below chi2's 95% point (21.03 for 12 segments).
TEST(JudgeCandidate, BeatsTheBestOfTheNullRunsNotTheBaseRun) {
  // 12 terms: 8 of the fit tests', 4 of the held-out tests' (every value exact in binary).
  auto run = [](double all, double held) {
    LoopRun r;
    for (int i = 0; i < 8; ++i) r.terms.push_back((all - held) / 8.0), r.term_held_out.push_back(false);
    for (int i = 0; i < 4; ++i) r.terms.push_back(held / 4.0), r.term_held_out.push_back(true);
    r.all = chi_square_of(r, Chi2Tests::all);
    r.fit = chi_square_of(r, Chi2Tests::fit);
    r.held_out = chi_square_of(r, Chi2Tests::held_out);
    return r;
  };
  const std::vector<LoopRun> null{run(30.0, 10.0), run(22.0, 9.0), run(25.0, 6.0)};
  CandidateFit f;
  f.run = run(20.0, 5.0);  // 20 + 2.48 > 22
  judge_candidate(f, null, true);
  EXPECT_DOUBLE_EQ(f.null_chi2, 22.0);
  EXPECT_DOUBLE_EQ(f.null_held_out_chi2, 6.0);
  EXPECT_NEAR(f.delta_bic, 20.0 + std::log(12.0) - 22.0, 1e-12);
  EXPECT_FALSE(f.accepted);
  EXPECT_TRUE(f.within_noise);
  f.run = run(15.0, 6.5);  // beats the chi2, not the held-out tests
  judge_candidate(f, null, true);
  EXPECT_FALSE(f.held_out_better);
  EXPECT_FALSE(f.accepted);
  judge_candidate(f, null, false);  // no held-out tests: nothing to worsen
  EXPECT_TRUE(f.accepted);
  f.run = run(19.0, 5.0);
  judge_candidate(f, null, true);
  EXPECT_TRUE(f.accepted);
  EXPECT_TRUE(f.within_noise);
  f.run = run(21.5, 5.0);
  judge_candidate(f, {run(40.0, 10.0)}, true);
  EXPECT_TRUE(f.accepted);
  EXPECT_FALSE(f.within_noise);
  EXPECT_THROW(judge_candidate(f, {}, true), std::invalid_argument);
}

// A candidate whose gauge read no modulus has no laboratory E term: over its own 13 terms it reads
// 22, below every null run's 14 (27-35); its missing term is counted as the null runs' worst
// reading of it (9): 31 + ln 14 = 33.6 against the null's 27, not accepted. One that beats the
// null with that term counted (12 + 9 + 1 + 2.6 = 24.6) is.
TEST(JudgeCandidate, CountsATermTheCandidateLacksAsTheWorstReadingOfIt) {
  auto run = [](double curves, double held, double lab_E, double lab_nu) {
    LoopRun r;
    for (int i = 0; i < 8; ++i) r.terms.push_back((curves - held) / 8.0), r.term_held_out.push_back(false);
    for (int i = 0; i < 4; ++i) r.terms.push_back(held / 4.0), r.term_held_out.push_back(true);
    for (double z2 : {lab_E, lab_nu}) r.terms.push_back(z2), r.term_held_out.push_back(false);
    r.all = chi_square_of(r, Chi2Tests::all);
    r.fit = chi_square_of(r, Chi2Tests::fit);
    r.held_out = chi_square_of(r, Chi2Tests::held_out);
    return r;
  };
  const std::vector<LoopRun> null{run(30.0, 10.0, 4.0, 1.0), run(22.0, 9.0, 9.0, 1.0), run(25.0, 6.0, 1.0, 1.0)};
  CandidateFit f;
  f.run = run(21.0, 5.0, NAN, 1.0);
  EXPECT_EQ(f.run.all.segments, 13);
  EXPECT_DOUBLE_EQ(f.run.all.value, 22.0);
  judge_candidate(f, null, true);
  EXPECT_DOUBLE_EQ(f.null_chi2, 27.0);  // the third null run, all 14 terms its own
  EXPECT_NEAR(f.delta_bic, 31.0 + std::log(14.0) - 27.0, 1e-12);
  EXPECT_TRUE(f.held_out_better);
  EXPECT_FALSE(f.accepted);
  f.run = run(12.0, 5.0, NAN, 1.0);
  judge_candidate(f, null, true);
  EXPECT_NEAR(f.delta_bic, 22.0 + std::log(14.0) - 27.0, 1e-12);
  EXPECT_TRUE(f.accepted);
}

// The runs' chi2 as they are compared: with the same terms each run's own sums to the last bit; a
// term one run lacks is counted as the worst reading of it among the others, one no run has not at
// all; the fit and held-out selections read only their tests' terms; runs with different term
// orders are refused.
TEST(ChiSquare, ARunThatLacksATermCountsTheWorstReadingOfIt) {
  auto run = [](std::vector<double> terms) {
    LoopRun r;
    r.terms = std::move(terms);
    r.term_held_out = {false, true, false, false};
    return r;
  };
  const LoopRun a = run({1.0, 2.0, 3.0, 4.0}), b = run({0.5, 1.5, NAN, 2.0}), d = run({3.0, 3.0, NAN, 3.0}),
                e = run({1.0, 2.0, NAN, 4.0});
  const ChiSquare own = chi_square_of(a, Chi2Tests::all);
  EXPECT_EQ(own.value, 10.0);
  EXPECT_EQ(own.segments, 4);
  EXPECT_EQ(chi_square_of(a, Chi2Tests::fit).value, 8.0);
  EXPECT_EQ(chi_square_of(a, Chi2Tests::held_out).value, 2.0);
  EXPECT_EQ(chi_square_of(b, Chi2Tests::all).segments, 3);
  const std::vector<ChiSquare> same = comparable_chi_square({&a, &a}, Chi2Tests::all);
  EXPECT_EQ(same[0].value, own.value);
  EXPECT_EQ(same[1].segments, own.segments);
  const std::vector<ChiSquare> all = comparable_chi_square({&a, &b, &d}, Chi2Tests::all);
  EXPECT_EQ(all[0].value, 10.0);
  EXPECT_EQ(all[1].value, 7.0);  // 0.5 + 1.5 + a's 3 + 2
  EXPECT_EQ(all[1].segments, 4);
  EXPECT_EQ(all[2].value, 12.0);
  const std::vector<ChiSquare> fit = comparable_chi_square({&a, &b}, Chi2Tests::fit);
  EXPECT_EQ(fit[0].value, 8.0);
  EXPECT_EQ(fit[0].segments, 3);
  EXPECT_EQ(fit[1].value, 5.5);
  const std::vector<ChiSquare> held = comparable_chi_square({&a, &b}, Chi2Tests::held_out);
  EXPECT_EQ(held[0].value, 2.0);
  EXPECT_EQ(held[1].value, 1.5);
  const std::vector<ChiSquare> none = comparable_chi_square({&e, &b}, Chi2Tests::all);  // neither has the third
  EXPECT_EQ(none[0].value, 7.0);
  EXPECT_EQ(none[0].segments, 3);
  EXPECT_EQ(none[1].value, 4.0);
  // d's own 9 reads below a's 10, but with a's reading of the term it lacks it is 12.
  EXPECT_LT(chi_square_of(d, Chi2Tests::all).value, own.value);
  EXPECT_FALSE(lower_chi_square(d, a, Chi2Tests::all));
  EXPECT_TRUE(lower_chi_square(a, d, Chi2Tests::all));
  LoopRun shorter = a;
  shorter.terms.pop_back();
  shorter.term_held_out.pop_back();
  EXPECT_THROW(comparable_chi_square({&a, &shorter}, Chi2Tests::all), std::invalid_argument);
  LoopRun reflagged = a;
  reflagged.term_held_out = {true, false, false, false};
  EXPECT_THROW(comparable_chi_square({&a, &reflagged}, Chi2Tests::all), std::invalid_argument);
  EXPECT_TRUE(comparable_chi_square({}, Chi2Tests::all).empty());
}

TEST(ChiSquare, NinetyFivePercentPointMatchesTheTable) {
  // Tables: 3.841 (1), 18.307 (10), 43.773 (30); Wilson-Hilferty is within 2.5% at n = 1.
  EXPECT_NEAR(chi_square_95(1), 3.841, 0.025 * 3.841);
  EXPECT_NEAR(chi_square_95(10), 18.307, 0.002 * 18.307);
  EXPECT_NEAR(chi_square_95(30), 43.773, 0.001 * 43.773);
  EXPECT_EQ(chi_square_95(0), 0.0);
}

TEST(Projection, ExplainsAScaledSignatureFullyAndAWrongWayOneNotAtAll) {
  const std::vector<double> s{1.0, -2.0, 0.5, 0.0};
  std::vector<double> r = s;
  for (double& v : r) v *= 2.0;
  Projection p = project(r, s);
  EXPECT_NEAR(p.amplitude, 2.0, 1e-12);
  EXPECT_NEAR(p.explained, 1.0, 1e-12);
  for (double& v : r) v = -v;
  EXPECT_EQ(project(r, s).explained, 0.0);  // the effect pushes the wrong way
  EXPECT_EQ(project({0.0, 0.0, 1.0, 0.0}, {1.0, 0.0, 0.0, 0.0}).explained, 0.0);
  // Half the residual along s, half across: explains |r.s|^2 / (|r|^2 |s|^2) = 0.5.
  EXPECT_NEAR(project({1.0, 1.0}, {1.0, 0.0}).explained, 0.5, 1e-12);
  EXPECT_THROW(project({1.0}, {1.0, 2.0}), std::invalid_argument);
}

TEST(EffectCandidates, EachSwitchesOnItsEffectAtItsProbeAndNoneAtItsLowerBound) {
  const dem::Parameters base;
  for (const auto& e : dem::effect_catalogue()) {  // every effect is a candidate, and every variant an effect's
    const auto& all = effect_candidates();
    EXPECT_NE(std::find_if(all.begin(), all.end(), [&](const EffectCandidate& c) { return c.effect == e->name(); }), all.end())
        << e->name();
  }
  for (const EffectCandidate& c : effect_candidates()) {
    const auto& cat = dem::effect_catalogue();
    EXPECT_NE(std::find_if(cat.begin(), cat.end(), [&](const auto& e) { return e->name() == c.catalogue_effect(); }), cat.end())
        << c.effect;
  }
  for (const EffectCandidate& c : effect_candidates()) {
    ASSERT_LT(c.lo, c.probe) << c.effect;
    ASSERT_LT(c.probe, c.hi) << c.effect;
    const dem::Parameters on = with_effect(base, c, c.probe, 80e9);
    const auto active = dem::active_effects(on);
    if (c.effect == "end_friction") {  // acts through the platens' keys
      EXPECT_EQ(on.platens.friction, c.probe);
      continue;
    }
    EXPECT_NE(std::find(active.begin(), active.end(), c.catalogue_effect()), active.end()) << c.effect;
    if (!c.log_scale) {
      EXPECT_TRUE(dem::active_effects(with_effect(base, c, c.lo, 80e9)).empty()) << c.effect;
    }
  }
  // The compliance ratio is k_specimen / k_machine with k_specimen = E A / H.
  const dem::Parameters k = with_effect(base, effect_candidate("machine_compliance"), 0.5, 80e9);
  const double A = M_PI * 0.25 * base.specimen.diameter * base.specimen.diameter;
  EXPECT_NEAR(k.effects.at("machine_compliance.stiffness_N_per_m"), 80e9 * A / (base.specimen.height * 0.5), 1.0);
  EXPECT_THROW(effect_candidate("no_such_effect"), dem::InputError);
  // crack_closure is microcracks with gaps 10x the effect's default, at the fraction searched.
  const dem::Parameters cc = with_effect(base, effect_candidate("crack_closure"), 0.25, 80e9);
  EXPECT_EQ(cc.effects.at("microcracks.fraction"), 0.25);
  EXPECT_EQ(cc.effects.at("microcracks.max_gap_strain"), 1e-3);
  const dem::Parameters mc = with_effect(base, effect_candidate("microcracks"), 0.25, 80e9);
  EXPECT_EQ(mc.effects.count("microcracks.max_gap_strain"), 0u);  // the effect's default, 1e-4
}

namespace {
std::filesystem::path scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("rockdem_loop_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}
void write(const std::filesystem::path& f, const std::string& text) { std::ofstream(f) << text; }
const char* header = "name: t\nstress_measure: sigma_1\n";
}  // namespace

TEST(DatasetFormat, ReadsLateralStrainUncertaintyStrainMeasureAndTestType) {
  const auto d = scratch("fields");
  write(d / "dataset.yaml", std::string(header) +
                                "strain_measure: gauge\nuncertainty: {stress_MPa: 2, strain: 1e-4}\n"
                                "specimen: {diameter_mm: 50, height_mm: 100}\n"
                                "tests:\n  - {confining_MPa: 5, type: triaxial, file: a.csv}\n");
  write(d / "a.csv", "# x\naxial_strain,axial_stress_MPa,lateral_strain\n0,5,0\n0.001,60,0.0003\n0.002,100,0.0008\n");
  const Dataset ds = read_dataset(d.string());
  EXPECT_EQ(ds.strain_measure, StrainMeasure::gauge);
  EXPECT_DOUBLE_EQ(ds.uncertainty.stress, 2e6);
  EXPECT_DOUBLE_EQ(ds.uncertainty.strain, 1e-4);
  EXPECT_DOUBLE_EQ(ds.specimen_height, 0.1);
  ASSERT_EQ(ds.tests.size(), 1u);
  EXPECT_EQ(ds.tests[0].type, dem::TestKind::triaxial);
  ASSERT_EQ(ds.tests[0].lateral_strain.size(), 3u);
  EXPECT_DOUBLE_EQ(ds.tests[0].lateral_strain[2], 0.0008);
  EXPECT_TRUE(ds.tests[0].volumetric_strain.empty());
}

TEST(DatasetFormat, RefusesMalformedDatasetsWithOneLineNamingTheProblem) {
  const auto d = scratch("bad");
  write(d / "a.csv", "axial_strain,axial_stress_MPa\n0,0\n0.001,50\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bogus: 1\ntests:\n  - {confining_MPa: 0, file: a.csv}\n", "unknown key 'bogus'"},
      {"tests:\n  - {confining_MPa: 0, file: a.csv, colour: red}\n", "unknown key 'colour'"},
      {"tests:\n  - {confining_MPa: 5, type: uniaxial, file: a.csv}\n", "uniaxial needs 0"},
      {"tests:\n  - {confining_MPa: 0, type: shear, file: a.csv}\n", "valid uniaxial | triaxial"},
      {"strain_measure: laser\ntests:\n  - {confining_MPa: 0, file: a.csv}\n", "valid platen | ram | gauge | unknown"},
      {"uncertainty: {stress_MPa: -1}\ntests:\n  - {confining_MPa: 0, file: a.csv}\n", "uncertainty.stress_MPa"},
      {"uncertainty: {stress_MPa: 1, strian: 1}\ntests:\n  - {confining_MPa: 0, file: a.csv}\n", "unknown key 'strian'"},
      {"uncertainty: {stress_MPa: 1, strain: 1e-4, lateral_strain: -1}\ntests:\n  - {confining_MPa: 0, file: a.csv}\n",
       "uncertainty.lateral_strain"},
      {"laboratory: {E: 50}\ntests:\n  - {confining_MPa: 0, file: a.csv}\n", "unknown key 'E'"},
  };
  for (const auto& [yaml, message] : cases) {
    write(d / "dataset.yaml", std::string(header) + yaml);
    try {
      read_dataset(d.string());
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const dem::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(message), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
  write(d / "dataset.yaml", std::string(header) + "tests:\n  - {confining_MPa: 0, file: b.csv}\n");
  write(d / "b.csv", "axial_strain,axial_stress_MPa,temperature\n0,0,20\n");
  EXPECT_THROW(read_dataset(d.string()), dem::InputError);  // unknown column
  write(d / "b.csv", "axial_strain,axial_stress_MPa,lateral_strain\n0,0,0\n0.001,50\n");
  EXPECT_THROW(read_dataset(d.string()), dem::InputError);  // a row without its lateral strain
}

TEST(DatasetFormat, WrittenDatasetReadsBackToItsPrecision) {
  const auto d = scratch("roundtrip");
  Dataset w;
  w.name = "roundtrip";
  w.rock = "model rock";
  w.stress_measure = "sigma_1";
  w.strain_measure = StrainMeasure::platen;
  w.uncertainty = {2.5e6, 1.2e-4, 3.5e-5};
  w.specimen_diameter = 8e-3;
  w.specimen_height = 16e-3;
  w.laboratory.E = 71.25e9;
  w.laboratory.nu = 0.25;
  for (double p : {0.0, 10e6}) {
    MeasuredTest t;
    t.confining_pressure = p;
    t.type = p > 0 ? dem::TestKind::triaxial : dem::TestKind::uniaxial;
    t.axial_strain = {0.0, 1e-3, 2.123456789e-3};
    t.sigma_1 = {p, p + 70e6, p + 123.456789e6};
    t.lateral_strain = {0.0, 2e-4, 6e-4};
    w.tests.push_back(t);
  }
  write_dataset(d.string(), w, "a test", "written by a test");
  const Dataset r = read_dataset(d.string());
  EXPECT_EQ(r.name, "roundtrip");
  EXPECT_DOUBLE_EQ(r.uncertainty.stress, 2.5e6);
  EXPECT_NEAR(r.uncertainty.lateral_strain, 3.5e-5, 1e-15);
  EXPECT_NEAR(r.laboratory.E, 71.25e9, 1.0);
  ASSERT_EQ(r.tests.size(), 2u);
  EXPECT_EQ(r.tests[1].type, dem::TestKind::triaxial);
  EXPECT_NEAR(r.tests[1].sigma_1[2], 10e6 + 123.456789e6, 1.0);
  EXPECT_NEAR(r.tests[1].axial_strain[2], 2.123456789e-3, 1e-12);
  EXPECT_NEAR(r.tests[0].lateral_strain[2], 6e-4, 1e-15);
  EXPECT_NEAR(r.tests[1].peak_sigma_1, 10e6 + 123.456789e6, 1.0);
}

// The loop's base starts from an input file (e.g. the calibrated LdB set with its interaction
// range), then the overrides; --quick's small specimen and the 3% strain cap still apply.
TEST(MeasuredLoop, BaseStartsFromTheInputFileThenTheOverrides) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "rockdem_loop_input";
  std::filesystem::create_directories(dir);
  const std::filesystem::path yaml = dir / "set.yaml";
  {
    std::ofstream f(yaml);
    f << "contact:\n  interaction_range: 1.5\n  tensile_MPa: 42.1\n  cohesion_MPa: 416\n";
  }
  const LoopSettings s = loop_settings(true, {"contact.cohesion_MPa=200"}, 2, yaml.string());
  EXPECT_EQ(s.base.contact.interaction_range, 1.5);
  EXPECT_NEAR(s.base.contact.tensile_strength, 42.1e6, 1.0);
  EXPECT_NEAR(s.base.contact.cohesion, 200e6, 1.0);  // the override wins
  EXPECT_EQ(s.base.specimen.particles, 300);          // --quick's specimen
  EXPECT_EQ(s.base.test.max_strain, 0.03);
  const LoopSettings paper = loop_settings(true, {}, 2);
  EXPECT_EQ(paper.base.contact.interaction_range, 1.3);
  EXPECT_THROW(loop_settings(true, {}, 2, (dir / "absent.yaml").string()), dem::InputError);
}

// The loop's two noise models make the parameter sets they say (measured_loop.hpp, Realizations).
TEST(Realizations, StrengthScalingAndBondOrderMakeTheParametersTheyName) {
  const dem::Parameters p = dem::read_parameters("");
  const auto scaled = realization_parameters(p, Realizations::strength_scaling);
  ASSERT_EQ(scaled.size(), 3u);
  const double f[3] = {1.001, 0.999, 1.002};
  for (int r = 0; r < 3; ++r) {
    EXPECT_DOUBLE_EQ(scaled[r].second.contact.cohesion, p.contact.cohesion * f[r]);
    EXPECT_DOUBLE_EQ(scaled[r].second.contact.tensile_strength, p.contact.tensile_strength * f[r]);
    EXPECT_TRUE(scaled[r].second.effects.empty());
  }
  const auto reordered = realization_parameters(p, Realizations::bond_order);
  ASSERT_EQ(reordered.size(), 3u);
  for (int r = 0; r < 3; ++r) {
    const dem::Parameters& q = reordered[r].second;
    EXPECT_EQ(q.contact.cohesion, p.contact.cohesion);
    EXPECT_EQ(q.contact.tensile_strength, p.contact.tensile_strength);
    EXPECT_EQ(q.effects.at("bond_strength.lognormal_cv"), bond_order_cv);
    EXPECT_EQ(q.effects.at("bond_strength.seed"), r + 1.0);
    EXPECT_TRUE(dem::invalid_effects(q).empty());
  }
  // A heterogeneity the parameters draw already (the bond_strength candidate) is redrawn, not added to.
  const dem::Parameters drawn = dem::read_parameters("", {"effects.bond_strength.weibull_modulus=5", "effects.bond_strength.seed=7"});
  const auto redrawn = realization_parameters(drawn, Realizations::bond_order);
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(redrawn[r].second.effects.count("bond_strength.lognormal_cv"), 0u);
    EXPECT_EQ(redrawn[r].second.effects.at("bond_strength.weibull_modulus"), 5.0);
    EXPECT_EQ(redrawn[r].second.effects.at("bond_strength.seed"), 8.0 + r);
  }
  EXPECT_EQ(parse_realizations("bond-order"), Realizations::bond_order);
  EXPECT_EQ(parse_realizations(realizations_name(Realizations::strength_scaling)), Realizations::strength_scaling);
  EXPECT_THROW(parse_realizations("shuffled"), dem::InputError);
  // Only a history of the new kind carries the key, so histories written before it resume.
  LoopSettings s;
  s.base = p;
  Dataset d;
  EXPECT_FALSE(s.as_json(d, "x").contains("realizations"));
  s.realizations = Realizations::bond_order;
  EXPECT_EQ(s.as_json(d, "x").at("realizations"), "bond-order");
}

// An accepted candidate names a value only when its search bounds its sd (measured_loop.hpp).
TEST(NamesAValue, AnAcceptedCandidateWithABoundedSdOnly) {
  CandidateFit f;
  f.accepted = true;
  f.sigma = 0.05;
  EXPECT_TRUE(names_a_value(f));
  f.sigma = NAN;  // least chi2 on the range's bound (the LdB curves' end friction 0.6, stop 30)
  EXPECT_FALSE(names_a_value(f));
  f.sigma = 0.05;
  f.accepted = false;
  EXPECT_FALSE(names_a_value(f));
}
