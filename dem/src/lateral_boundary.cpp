#include "dem/lateral_boundary.hpp"

#include "dem/measurement.hpp"
#include "dem/membrane.hpp"
#include "dem/servo_wall.hpp"
#include "dem/test_protocol.hpp"

namespace dem {

void FreeSurface::begin_axial(const Particles& s) { boundary_ = lateral_boundary_particles(s, radius_); }

std::unique_ptr<LateralBoundary> make_lateral_boundary(Simulation& sim, const Parameters& p, std::size_t top,
                                                       std::size_t bottom, double mean_radius) {
  const double radius = 0.5 * p.specimen.diameter;
  const bool confined = test_protocol(p.test.type).confinement;
  if (!confined) return std::make_unique<FreeSurface>(radius);
  if (p.test.lateral_boundary == LateralBoundaryKind::servo_wall)
    return std::make_unique<ServoWall>(sim, p.contact, radius, mean_radius, top, bottom);
  const std::vector<Wall>& w = sim.walls();
  const double lateral_area0 = 2.0 * pi * radius * (w[top].point.z() - w[bottom].point.z());  // A_b of Eq. 6
  return std::make_unique<MembraneBoundary>(sim, lateral_area0, p.test.membrane_interval, p.test.membrane_current_area);
}

}  // namespace dem
