// The membrane boundary of Section 3.1 (Eq. 6): the confining pressure acts as radial forces on the
// spheres of the lateral surface, not through a wall.
//
// Boundary spheres are found with a cell algorithm over the lateral surface: the surface is cut
// into cells of about one mean sphere diameter in angle and height, and in each cell the sphere
// reaching furthest out (centre radius + R) is a boundary sphere. The set is re-identified every
// `reidentify_interval` steps; the spheres it gains and loses are counted. Each boundary sphere i
// gets the radial, inward force at its centre
//     F_i = pi R_i^2 A_b / (sum_j pi R_j^2) p                                        (Eq. 6)
// with A_b the initial lateral area 2 pi r0 H0 (the paper), or, as an option, the current bulged
// area 2 pi <r> H. The force magnitudes sum to p A_b; forces through the centres and along radii
// exert no torque about the axis; the net force is not zero in general and is reported.
#pragma once

#include "dem/lateral_boundary.hpp"
#include "dem/simulation.hpp"

#include <cstdint>
#include <vector>

namespace dem {

// Boundary spheres of the lateral surface by the cell algorithm (header).
std::vector<std::int32_t> membrane_boundary_particles(const Particles& s, double cell_size);

class Membrane : public ForceHook {
public:
  Membrane(double pressure, double initial_lateral_area, int reidentify_interval, bool current_area);

  void apply(Simulation& sim) override;
  void set_pressure(double p) { pressure_ = p; }
  double pressure() const { return pressure_; }

  const std::vector<std::int32_t>& boundary() const { return boundary_; }
  double area_used() const { return area_used_; }         // A_b of the last step, m^2
  double force_magnitude_sum() const { return sum_; }     // sum |F_i|, N (= p A_b)
  const Vec3& net_force() const { return net_force_; }    // N
  double axial_torque() const { return axial_torque_; }   // N m about the specimen axis
  std::int64_t gained() const { return gained_; }         // spheres added over all re-identifications
  std::int64_t lost() const { return lost_; }

  void save_state(StateWriter& w) const;  // checkpoints (dem/state_io.hpp)
  void load_state(StateReader& r);

private:
  template <class IO, class M>
  friend void membrane_io(IO& io, M& m);
  void identify(const Particles& s);

  double pressure_;
  double initial_area_;
  int interval_;
  bool current_area_;
  std::int64_t steps_ = 0;
  double cell_size_ = 0.0;
  std::vector<std::int32_t> boundary_;
  double area_used_ = 0.0, sum_ = 0.0, axial_torque_ = 0.0;
  Vec3 net_force_ = Vec3::Zero();
  std::int64_t gained_ = 0, lost_ = 0;
};

// The membrane as a test's lateral boundary (dem/lateral_boundary.hpp): it adds the Eq. 6 hook to
// the simulation and sets its pressure before every step.
class MembraneBoundary : public LateralBoundary {
public:
  MembraneBoundary(Simulation& sim, double initial_lateral_area, int reidentify_interval, bool current_area);
  const char* name() const override { return "membrane"; }
  void hold_pressure(Simulation&, double pressure) override { membrane_->set_pressure(pressure); }
  const std::vector<std::int32_t>& particles() const override { return membrane_->boundary(); }
  LateralBoundaryReport report() const override;
  void save_state(StateWriter& w) const override { membrane_->save_state(w); }
  void load_state(StateReader& r) override { membrane_->load_state(r); }

private:
  std::shared_ptr<Membrane> membrane_;
};

}  // namespace dem
