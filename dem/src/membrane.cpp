#include "dem/membrane.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

std::vector<std::int32_t> membrane_boundary_particles(const Particles& s, double cell_size) {
  double z_lo = 1e300, z_hi = -1e300, outer = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    z_lo = std::min(z_lo, s.position[i].z());
    z_hi = std::max(z_hi, s.position[i].z());
    outer = std::max(outer, std::hypot(s.position[i].x(), s.position[i].y()) + s.radius[i]);
  }
  const int n_theta = std::max(6, static_cast<int>(std::round(2.0 * pi * outer / cell_size)));
  const int n_z = std::max(1, static_cast<int>(std::round((z_hi - z_lo) / cell_size)));
  const std::size_t n_cells = static_cast<std::size_t>(n_theta) * n_z;
  std::vector<std::size_t> cell_of(s.size());
  std::vector<double> reach(s.size()), cell_reach(n_cells, -1.0), slice_reach(n_z, -1.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3& x = s.position[i];
    const double theta = std::atan2(x.y(), x.x()) + pi;  // [0, 2 pi]
    const int it = std::min(n_theta - 1, static_cast<int>(theta / (2.0 * pi) * n_theta));
    const int iz = std::clamp(static_cast<int>((x.z() - z_lo) / (z_hi - z_lo + 1e-300) * n_z), 0, n_z - 1);
    cell_of[i] = static_cast<std::size_t>(iz) * n_theta + it;
    reach[i] = std::hypot(x.x(), x.y()) + s.radius[i];
    cell_reach[cell_of[i]] = std::max(cell_reach[cell_of[i]], reach[i]);
    slice_reach[iz] = std::max(slice_reach[iz], reach[i]);
  }
  // A sphere is on the membrane if it reaches within one cell size (about a diameter) of the
  // outermost sphere of its cell, and its cell's outermost sphere is within two cell sizes of the
  // outermost of its height slice: a cell that holds no surface sphere adds nothing.
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t c = cell_of[i];
    const int iz = static_cast<int>(c / n_theta);
    if (reach[i] > cell_reach[c] - 0.5 * cell_size && cell_reach[c] > slice_reach[iz] - cell_size)
      out.push_back(static_cast<std::int32_t>(i));
  }
  return out;
}

Membrane::Membrane(double pressure, double initial_lateral_area, int reidentify_interval, bool current_area)
    : pressure_(pressure),
      initial_area_(initial_lateral_area),
      interval_(std::max(1, reidentify_interval)),
      current_area_(current_area) {}

void Membrane::identify(const Particles& s) {
  if (cell_size_ == 0.0) {
    double r_mean = 0.0;
    for (const double r : s.radius) r_mean += r;
    cell_size_ = 2.0 * r_mean / static_cast<double>(s.size());
  }
  std::vector<std::int32_t> next = membrane_boundary_particles(s, cell_size_);
  if (!boundary_.empty()) {
    std::vector<std::int32_t> diff;
    std::set_difference(next.begin(), next.end(), boundary_.begin(), boundary_.end(), std::back_inserter(diff));
    gained_ += static_cast<std::int64_t>(diff.size());
    diff.clear();
    std::set_difference(boundary_.begin(), boundary_.end(), next.begin(), next.end(), std::back_inserter(diff));
    lost_ += static_cast<std::int64_t>(diff.size());
  }
  boundary_ = std::move(next);
}

void Membrane::apply(Simulation& sim) {
  Particles& s = sim.particles();
  if (steps_++ % interval_ == 0 || boundary_.empty()) identify(s);
  double projected = 0.0;  // sum_j pi R_j^2
  for (const std::int32_t i : boundary_) projected += pi * s.radius[i] * s.radius[i];
  double area = initial_area_;
  if (current_area_) {
    double z_lo = 1e300, z_hi = -1e300, r_sum = 0.0;
    for (const std::int32_t i : boundary_) {
      z_lo = std::min(z_lo, s.position[i].z() - s.radius[i]);
      z_hi = std::max(z_hi, s.position[i].z() + s.radius[i]);
      r_sum += std::hypot(s.position[i].x(), s.position[i].y()) + s.radius[i];
    }
    area = 2.0 * pi * (r_sum / static_cast<double>(boundary_.size())) * (z_hi - z_lo);
  }
  area_used_ = area;
  const double scale = area * pressure_ / projected;  // Eq. 6: F_i = pi R_i^2 (A_b / sum) p
  Vec3 net = Vec3::Zero();
  double sum = 0.0, torque = 0.0;
  for (const std::int32_t i : boundary_) {
    const Vec3& x = s.position[i];
    const double rho = std::hypot(x.x(), x.y());
    if (rho == 0.0) continue;
    const double f = scale * pi * s.radius[i] * s.radius[i];
    const Vec3 force(-f * x.x() / rho, -f * x.y() / rho, 0.0);
    s.force[i] += force;
    net += force;
    sum += f;
    torque += x.x() * force.y() - x.y() * force.x();
  }
  net_force_ = net;
  sum_ = sum;
  axial_torque_ = torque;
}

template <class IO, class M>
void membrane_io(IO& io, M& m) {
  io.tag("membrane");
  io.value(m.pressure_);
  io.value(m.steps_);
  io.value(m.cell_size_);
  io.values(m.boundary_);
  io.value(m.area_used_);
  io.value(m.sum_);
  io.value(m.axial_torque_);
  io.value(m.net_force_);
  io.value(m.gained_);
  io.value(m.lost_);
}

void Membrane::save_state(StateWriter& w) const { membrane_io(w, *this); }
void Membrane::load_state(StateReader& r) { membrane_io(r, *this); }

MembraneBoundary::MembraneBoundary(Simulation& sim, double initial_lateral_area, int reidentify_interval,
                                   bool current_area)
    : membrane_(std::make_shared<Membrane>(0.0, initial_lateral_area, reidentify_interval, current_area)) {
  sim.add_hook(membrane_);
}

LateralBoundaryReport MembraneBoundary::report() const {
  return {membrane_->gained(), membrane_->lost(), membrane_->boundary().size(), membrane_->area_used()};
}

}  // namespace dem
