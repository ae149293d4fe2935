#include "calibration/gp_optimizer.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace calibration {

namespace {

// Uniform deviates from 53 bits of a 64-bit Mersenne twister: the same sequence on every platform.
struct Random {
  explicit Random(std::uint64_t seed) : rng(seed) {}
  double uniform() { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
  std::mt19937_64 rng;
};

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// The surrogate on the unit cube with standardised observations.
struct Gp {
  Vector length;         // per dimension, unit-cube units
  double noise = 1e-4;   // noise variance over the signal variance (signal variance 1)
  Matrix X;              // n x d
  Vector y;              // standardised
  Eigen::LLT<Matrix> llt;
  Vector alpha;

  double kernel(const Vector& a, const Vector& b) const {
    return std::exp(-0.5 * ((a - b).cwiseQuotient(length)).squaredNorm());
  }
  // Factorises K + noise I; returns the log marginal likelihood (-inf if not positive definite).
  double fit() {
    const Eigen::Index n = X.rows();
    Matrix K(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j <= i; ++j) K(i, j) = K(j, i) = kernel(X.row(i).transpose(), X.row(j).transpose());
    K.diagonal().array() += noise + 1e-10;
    llt.compute(K);
    if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
    alpha = llt.solve(y);
    const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    return -0.5 * y.dot(alpha) - 0.5 * log_det - 0.5 * static_cast<double>(n) * std::log(2.0 * M_PI);
  }
  void predict(const Vector& x, double& mean, double& var) const {
    Vector k(X.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i) k(i) = kernel(x, X.row(i).transpose());
    mean = k.dot(alpha);
    const Vector v = llt.matrixL().solve(k);
    var = std::max(1e-12, 1.0 - v.squaredNorm());
  }
};

double normal_pdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI); }
double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// Expected improvement below `best` (minimisation).
double expected_improvement(const Gp& gp, const Vector& x, double best) {
  double m, v;
  gp.predict(x, m, v);
  const double s = std::sqrt(v), z = (best - m) / s;
  return (best - m) * normal_cdf(z) + s * normal_pdf(z);
}

// The surrogate models ln(f + log_offset): Eq. 9 spans orders of magnitude between a corner of the
// box and the optimum, and a Gaussian process of f itself spends its resolution on the corners.
constexpr double log_offset = gp_log_offset;

struct Scaled {
  Matrix X;
  Vector y;
  double mean = 0.0, sd = 1.0;
};

Scaled scale(const std::vector<Point>& x, const std::vector<double>& f, const Point& lo, const Point& hi) {
  if (x.size() != f.size() || x.empty()) throw std::invalid_argument("GpOptimizer: no evaluated points");
  const std::size_t d = lo.size();
  Scaled s;
  s.X.resize(static_cast<Eigen::Index>(x.size()), static_cast<Eigen::Index>(d));
  s.y.resize(static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t k = 0; k < d; ++k) s.X(i, k) = (x[i][k] - lo[k]) / (hi[k] - lo[k]);
    if (!(f[i] >= 0.0)) throw std::invalid_argument("GpOptimizer: the objective must be >= 0 (as Eq. 9 is)");
    s.y(i) = std::log(f[i] + log_offset);  // resolves the low values the search is after
  }
  s.mean = s.y.mean();
  s.sd = std::sqrt((s.y.array() - s.mean).square().mean());
  if (!(s.sd > 0.0)) s.sd = 1.0;
  s.y = (s.y.array() - s.mean) / s.sd;
  return s;
}

// Maximum marginal likelihood over length scales in [0.05, 2] and noise in [noise_floor, 0.3]
// (log-uniform random search, then the best point refined by coordinate steps). The floor is the
// measured scatter's variance in the standardised units (1e-6 when none was measured).
Gp fitted(const Scaled& s, std::uint64_t seed, double measured_sd_ln) {
  const double floor_ln = std::log(std::clamp(std::pow(measured_sd_ln / s.sd, 2.0), 1e-6, 0.3));
  const Eigen::Index d = s.X.cols();
  Random random(seed);
  // A Gp is only copied once fitted: Eigen's LLT leaves its status unset until compute() (copying
  // an unfitted one read an invalid enum, found by UBSan).
  auto make = [&](const Vector& log_len, double log_noise, double* likelihood) {
    Gp g;
    g.X = s.X;
    g.y = s.y;
    g.length = log_len.array().exp();
    g.noise = std::exp(log_noise);
    const double l = g.fit();
    if (likelihood) *likelihood = l;
    return g;
  };
  auto likelihood = [&](const Vector& log_len, double log_noise) {
    double l = 0.0;
    make(log_len, log_noise, &l);
    return l;
  };
  Vector best_len = Vector::Constant(d, std::log(0.3));
  double best_noise = std::max(floor_ln, std::log(1e-3));
  double best = likelihood(best_len, best_noise);
  for (int trial = 0; trial < 150; ++trial) {
    Vector l(d);
    for (Eigen::Index k = 0; k < d; ++k) l(k) = std::log(0.05) + random.uniform() * (std::log(2.0) - std::log(0.05));
    const double nz = floor_ln + random.uniform() * (std::log(0.3) - floor_ln);
    const double v = likelihood(l, nz);
    if (v > best) {
      best = v;
      best_len = l;
      best_noise = nz;
    }
  }
  for (double step : {0.3, 0.1, 0.03}) {
    for (Eigen::Index k = 0; k <= d; ++k)
      for (double sign : {-1.0, 1.0}) {
        Vector l = best_len;
        double nz = best_noise;
        if (k < d) l(k) = std::clamp(l(k) + sign * step, std::log(0.05), std::log(2.0));
        else nz = std::clamp(nz + sign * 3.0 * step, floor_ln, std::log(0.3));
        const double v = likelihood(l, nz);
        if (v > best) {
          best = v;
          best_len = l;
          best_noise = nz;
        }
      }
  }
  return make(best_len, best_noise, nullptr);
}

// The point of the unit cube with the largest value of `score`: 2000 random candidates, the best
// five refined by coordinate search.
template <class Score>
Vector maximise(const Gp& gp, Random& random, Score&& score) {
  const Eigen::Index d = gp.X.cols();
  std::vector<std::pair<double, Vector>> pool;
  for (int i = 0; i < 2000; ++i) {
    Vector x(d);
    for (Eigen::Index k = 0; k < d; ++k) x(k) = random.uniform();
    pool.emplace_back(score(x), x);
  }
  std::partial_sort(pool.begin(), pool.begin() + 5, pool.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  std::pair<double, Vector> winner = pool[0];
  for (int c = 0; c < 5; ++c) {
    auto [value, x] = pool[c];
    for (double step = 0.1; step > 1e-3; step *= 0.5)
      for (bool moved = true; moved;) {
        moved = false;
        for (Eigen::Index k = 0; k < d; ++k)
          for (double sign : {-1.0, 1.0}) {
            Vector y = x;
            y(k) = std::clamp(y(k) + sign * step, 0.0, 1.0);
            const double v = score(y);
            if (v > value) {
              value = v;
              x = y;
              moved = true;
            }
          }
      }
    if (value > winner.first) winner = {value, x};
  }
  return winner.second;
}

}  // namespace

GpOptimizer::GpOptimizer(Point lower, Point upper, std::uint64_t seed)
    : lower_(std::move(lower)), upper_(std::move(upper)), seed_(seed) {
  if (lower_.size() != upper_.size() || lower_.empty()) throw std::invalid_argument("GpOptimizer: bounds of unequal size");
  for (std::size_t k = 0; k < lower_.size(); ++k)
    if (!(upper_[k] > lower_[k])) throw std::invalid_argument("GpOptimizer: an empty or reversed bound");
}

std::vector<Point> GpOptimizer::space_filling(int n) const {
  const std::size_t d = lower_.size();
  Random random(seed_);
  std::vector<Point> best;
  double best_gap = -1.0;
  for (int trial = 0; trial < 64; ++trial) {
    std::vector<Point> u(n, Point(d));
    for (std::size_t k = 0; k < d; ++k) {
      std::vector<int> order(n);
      for (int i = 0; i < n; ++i) order[i] = i;
      for (int i = n - 1; i > 0; --i) std::swap(order[i], order[static_cast<int>(random.uniform() * (i + 1))]);
      for (int i = 0; i < n; ++i) u[i][k] = (order[i] + random.uniform()) / n;
    }
    double gap = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < i; ++j) {
        double s = 0.0;
        for (std::size_t k = 0; k < d; ++k) s += (u[i][k] - u[j][k]) * (u[i][k] - u[j][k]);
        gap = std::min(gap, s);
      }
    if (gap > best_gap) {
      best_gap = gap;
      best = u;
    }
  }
  for (Point& p : best)
    for (std::size_t k = 0; k < d; ++k) p[k] = lower_[k] + p[k] * (upper_[k] - lower_[k]);
  return best;
}

std::vector<Point> GpOptimizer::propose(const std::vector<Point>& x, const std::vector<double>& f, int q) const {
  const Scaled s = scale(x, f, lower_, upper_);
  Gp gp = fitted(s, seed_ + x.size(), noise_sd_ln_);
  Random random(seed_ * 7919 + x.size());
  std::vector<Point> out;
  for (int b = 0; b < q; ++b) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < gp.X.rows(); ++i) {  // the best predicted value at the data (noise-robust)
      double m, v;
      gp.predict(gp.X.row(i).transpose(), m, v);
      best = std::min(best, m);
    }
    // The first point of a batch maximises expected improvement; the next one goes where the
    // surrogate's mean is lowest (exploitation, unless it repeats a point already there), the rest
    // by expected improvement again with the chosen points believed at their predicted means.
    Vector u = maximise(gp, random, [&](const Vector& x) { return expected_improvement(gp, x, best); });
    if (b == 1) {
      const Vector v = maximise(gp, random, [&](const Vector& x) {
        double m, var;
        gp.predict(x, m, var);
        return -m;
      });
      double nearest = INFINITY;
      for (Eigen::Index i = 0; i < gp.X.rows(); ++i) nearest = std::min(nearest, (gp.X.row(i).transpose() - v).norm());
      if (nearest > 0.02) u = v;
    }
    Point p(lower_.size());
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = lower_[k] + u(k) * (upper_[k] - lower_[k]);
    out.push_back(p);
    if (b + 1 == q) break;
    // Kriging believer: the chosen point joins the data at its predicted mean.
    double m, v;
    gp.predict(u, m, v);
    gp.X.conservativeResize(gp.X.rows() + 1, Eigen::NoChange);
    gp.X.row(gp.X.rows() - 1) = u.transpose();
    gp.y.conservativeResize(gp.y.size() + 1);
    gp.y(gp.y.size() - 1) = m;
    gp.fit();
  }
  return out;
}

GpOptimizer::Prediction GpOptimizer::predict(const std::vector<Point>& x, const std::vector<double>& f,
                                             const Point& at) const {
  const Scaled s = scale(x, f, lower_, upper_);
  const Gp gp = fitted(s, seed_ + x.size(), noise_sd_ln_);
  Vector u(static_cast<Eigen::Index>(at.size()));
  for (std::size_t k = 0; k < at.size(); ++k) u(k) = (at[k] - lower_[k]) / (upper_[k] - lower_[k]);
  double m, v;
  gp.predict(u, m, v);
  // Back from ln(f + offset): the median of the log-normal and its spread to first order.
  const double value = std::exp(s.mean + s.sd * m);
  return {value - log_offset, value * s.sd * std::sqrt(v)};
}

}  // namespace calibration
