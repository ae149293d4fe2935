#include "verification/strain_measures.hpp"

#include <Eigen/Dense>

#include <stdexcept>

namespace verification {

namespace {

// H minimising sum |y - H x|^2, symmetrised.
Eigen::Matrix3d symmetric_least_squares_map(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector3d>& y,
                                             const Eigen::Vector3d& x_mean, const Eigen::Vector3d& y_mean) {
  if (x.size() != y.size()) throw std::invalid_argument("strain fit: point and displacement counts differ");
  Eigen::Matrix3d xx = Eigen::Matrix3d::Zero(), yx = Eigen::Matrix3d::Zero();
  for (std::size_t p = 0; p < x.size(); ++p) {
    const Eigen::Vector3d dx = x[p] - x_mean, dy = y[p] - y_mean;
    xx += dx * dx.transpose();
    yx += dy * dx.transpose();
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(xx);
  if (lu.rank() < 3) throw std::invalid_argument("strain fit: the points do not span three dimensions");
  const Eigen::Matrix3d H = yx * lu.inverse();
  return 0.5 * (H + H.transpose());
}

}  // namespace

Eigen::Matrix3d best_fit_strain(const std::vector<Eigen::Vector3d>& x0, const std::vector<Eigen::Vector3d>& u) {
  Eigen::Vector3d xm = Eigen::Vector3d::Zero(), um = Eigen::Vector3d::Zero();
  for (std::size_t p = 0; p < x0.size() && p < u.size(); ++p) {
    xm += x0[p];
    um += u[p];
  }
  if (!x0.empty()) {
    xm /= static_cast<double>(x0.size());
    um /= static_cast<double>(x0.size());
  }
  return symmetric_least_squares_map(x0, u, xm, um);
}

Eigen::Matrix3d contact_best_fit_strain(const std::vector<Eigen::Vector3d>& l, const std::vector<Eigen::Vector3d>& du) {
  return symmetric_least_squares_map(l, du, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

}  // namespace verification
