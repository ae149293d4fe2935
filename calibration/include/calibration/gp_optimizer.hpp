// A batch Bayesian optimiser for an expensive, noisy objective on a box (the strength calibration
// of Section 4.2, where one evaluation is a computed failure envelope): a Gaussian-process surrogate
// with a squared-exponential kernel, one length scale per parameter and a noise variance, fitted by
// maximum marginal likelihood; the next points maximise expected improvement, several at once by
// the kriging believer (each chosen point joins the data at its predicted mean before the next is
// chosen), so a batch fills the cores; the second point of a batch goes where the surrogate's mean
// is lowest. The surrogate models ln(f + 1e-3) of an objective f >= 0 (Eq. 9 spans orders of
// magnitude). The start is a space-filling Latin hypercube. Every choice
// is a deterministic function of (evaluated points, seed): a resumed calibration proposes what the
// uninterrupted one did. Written on Eigen; the paper used SNOBFIT (its ref. 23).
#pragma once

#include <cstdint>
#include <vector>

namespace calibration {

using Point = std::vector<double>;

// The surrogate models ln(f + gp_log_offset) of the objective f.
constexpr double gp_log_offset = 1e-3;

class GpOptimizer {
public:
  GpOptimizer(Point lower, Point upper, std::uint64_t seed);

  // The objective's measured scatter (over packings at one point), as the standard deviation of
  // ln(f + 1e-3): the surrogate's noise is not fitted below it, so it does not chase packing noise.
  void set_measured_noise(double sd_of_ln_objective) { noise_sd_ln_ = sd_of_ln_objective; }

  // A maximin Latin hypercube of n points in the box (the best of 64 random ones).
  std::vector<Point> space_filling(int n) const;

  // The next q points given every evaluated point and its objective (to be minimised).
  std::vector<Point> propose(const std::vector<Point>& x, const std::vector<double>& f, int q) const;

  // The surrogate's prediction at a point after fitting to (x, f): mean and standard deviation in
  // the objective's units (for reports and tests).
  struct Prediction {
    double mean, sd;
  };
  Prediction predict(const std::vector<Point>& x, const std::vector<double>& f, const Point& at) const;

private:
  Point lower_, upper_;
  std::uint64_t seed_;
  double noise_sd_ln_ = 0.0;
};

}  // namespace calibration
