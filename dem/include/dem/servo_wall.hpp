// Confinement by a rigid, frictionless cylindrical wall whose radius is servo-controlled to the
// confining pressure (the conventional DEM triaxial cell, as in PFC), beside the paper's membrane
// (dem/membrane.hpp) so the two can be compared on one specimen. It starts at the outermost sphere
// surface and the sphere-wall contacts follow the mirror-sphere law (dem/contact_law.hpp).
#pragma once

#include "dem/lateral_boundary.hpp"

namespace dem {

class ServoWall : public LateralBoundary {
public:
  // Adds the wall to `sim` with the sphere-wall springs of `contact`; `top` and `bottom` are the
  // platens that bound its height.
  ServoWall(Simulation& sim, const ContactParameters& contact, double specimen_radius, double mean_radius,
            std::size_t top, std::size_t bottom);
  const char* name() const override { return "servo wall"; }
  void hold_pressure(Simulation& sim, double pressure) override;
  bool at_pressure(const Simulation& sim, double target, double tolerance) const override;
  void begin_axial(const Particles& s) override;
  const std::vector<std::int32_t>& particles() const override { return boundary_; }
  void save_state(StateWriter& w) const override { w.values(boundary_); }
  void load_state(StateReader& r) override { r.values(boundary_); }

  double stress(const Simulation& sim) const;  // Pa, the spheres' normal load on the wall over its area

private:
  double area(const Simulation& sim, double radius) const;
  std::size_t wall_, top_, bottom_;
  double E_c_, specimen_radius_, mean_radius_;
  std::vector<std::int32_t> boundary_;
};

}  // namespace dem
