// The specimen's lateral surface during a laboratory test (Section 3.1): what confines it and which
// spheres measure its lateral strain. A protocol (dem/laboratory_test.hpp) owns one and, before every
// step, tells it the pressure to hold; the boundary acts through its own hook or wall.
//   Membrane   (dem/membrane.hpp): Eq. 6, the pressure as radial forces on the boundary spheres,
//              which it re-identifies as the specimen deforms (the paper's boundary).
//   ServoWall  (dem/servo_wall.hpp): a rigid, frictionless cylinder whose radius follows the
//              pressure, the conventional alternative.
//   FreeSurface: nothing confines it (uniaxial, tension).
// ServoWall and FreeSurface measure with the spheres of the lateral surface fixed when the test
// starts and again when axial loading starts (dem/measurement.hpp: lateral_boundary_particles).
#pragma once

#include "dem/simulation.hpp"
#include "dem/state_io.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dem {

// What a boundary reports at the end of a test (the membrane's bookkeeping; zero for the others).
struct LateralBoundaryReport {
  std::int64_t gained = 0, lost = 0;  // membrane spheres gained / lost over all re-identifications
  std::size_t particles = 0;          // boundary spheres at the end
  double area = 0.0;                  // m^2, the A_b of Eq. 6 in the last step
};

class LateralBoundary {
public:
  virtual ~LateralBoundary() = default;
  virtual const char* name() const = 0;
  // Called before every step with the pressure (Pa) to hold during it.
  virtual void hold_pressure(Simulation& sim, double pressure) = 0;
  // Whether the boundary itself exerts `target` within the relative `tolerance` now (a wall that
  // is still closing in does not; force boundaries always do).
  virtual bool at_pressure(const Simulation&, double /*target*/, double /*tolerance*/) const { return true; }
  // Axial loading starts: strains count from here.
  virtual void begin_axial(const Particles&) {}
  // The spheres whose radial displacements give the lateral strain.
  virtual const std::vector<std::int32_t>& particles() const = 0;
  virtual LateralBoundaryReport report() const { return {}; }
  virtual void save_state(StateWriter& w) const = 0;
  virtual void load_state(StateReader& r) = 0;
};

// The lateral surface left free; its measuring spheres are fixed at the start of axial loading.
class FreeSurface : public LateralBoundary {
public:
  explicit FreeSurface(double specimen_radius) : radius_(specimen_radius) {}
  const char* name() const override { return "free surface"; }
  void hold_pressure(Simulation&, double) override {}
  void begin_axial(const Particles& s) override;
  const std::vector<std::int32_t>& particles() const override { return boundary_; }
  void save_state(StateWriter& w) const override { w.values(boundary_); }
  void load_state(StateReader& r) override { r.values(boundary_); }

private:
  double radius_;
  std::vector<std::int32_t> boundary_;
};

// The boundary a test's input asks for (test.lateral_boundary; unconfined tests: a free surface).
// `top`, `bottom`: the platens' walls in `sim`; `mean_radius`: of the spheres.
std::unique_ptr<LateralBoundary> make_lateral_boundary(Simulation& sim, const Parameters& p, std::size_t top,
                                                       std::size_t bottom, double mean_radius);

}  // namespace dem
