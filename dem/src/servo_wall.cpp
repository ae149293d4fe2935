#include "dem/servo_wall.hpp"

#include "dem/contact_law.hpp"
#include "dem/measurement.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

ServoWall::ServoWall(Simulation& sim, const ContactParameters& contact, double specimen_radius, double mean_radius,
                     std::size_t top, std::size_t bottom)
    : top_(top), bottom_(bottom), E_c_(contact.E_c), specimen_radius_(specimen_radius), mean_radius_(mean_radius) {
  const Particles& s = sim.particles();
  double outer = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    outer = std::max(outer, std::hypot(s.position[i].x(), s.position[i].y()) + s.radius[i]);
  wall_ = sim.add_wall(make_cylinder(Vec3::Zero(), outer, contact.E_c, contact.ks_kn, 0.0));  // frictionless, like the membrane
  boundary_ = lateral_boundary_particles(s, specimen_radius_);
}

double ServoWall::area(const Simulation& sim, double radius) const {
  const std::vector<Wall>& w = sim.walls();
  return 2.0 * pi * radius * (w[top_].point.z() - w[bottom_].point.z());
}

double ServoWall::stress(const Simulation& sim) const {
  const Wall& w = sim.walls()[wall_];
  return w.normal_force_sum / area(sim, w.radius);
}

// The radius grows while the spheres press on the wall harder than p and shrinks while they press
// less. The gain makes one step correct a fifth of the stress error through the springs of the
// spheres touching the wall (at least one), with the step capped at 0.1% of a mean radius so that a
// wall out of contact closes in smoothly.
void ServoWall::hold_pressure(Simulation& sim, double pressure) {
  Wall& w = sim.walls()[wall_];
  const double a = area(sim, w.radius);
  const double k_wall = wall_normal_stiffness(E_c_, mean_radius_) * std::max(1, w.n_contacts);
  const double step = std::clamp(0.2 * (stress(sim) - pressure) * a / k_wall, -1e-3 * mean_radius_, 1e-3 * mean_radius_);
  w.radial_velocity = step / sim.time_step();
}

bool ServoWall::at_pressure(const Simulation& sim, double target, double tolerance) const {
  return std::abs(stress(sim) - target) < tolerance * target;
}

void ServoWall::begin_axial(const Particles& s) { boundary_ = lateral_boundary_particles(s, specimen_radius_); }

}  // namespace dem
