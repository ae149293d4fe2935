// How the axial loading stage moves the top platen (Section 3.2, test.loading), one interface and
// two implementations:
//   VelocityLoading     the platen at constant velocity strain_rate * H0, one time step per advance
//   IncrementalLoading  the paper's: "the top-end displacement is increased by a certain amount,
//                       and this displacement is then kept constant until the system reaches
//                       equilibrium", judged by the balance of the two platen stresses
//                       (test.balance_tolerance, at most test.max_hold_steps); the increment grows by
//                       1.5 (up to 5x the first) when the balance came within 100 steps.
#pragma once

#include "dem/lateral_boundary.hpp"
#include "dem/parameters.hpp"
#include "dem/platens.hpp"
#include "dem/simulation.hpp"
#include "dem/state_io.hpp"

#include <cstdint>
#include <memory>

namespace dem {

class AxialLoading {
public:
  virtual ~AxialLoading() = default;
  virtual const char* name() const = 0;  // test.loading
  // The stage starts at platen gap h0 (m); direction +1 drives the platens together.
  virtual void begin(Simulation& sim, const Platens& platens, double h0, double direction) = 0;
  // Moves the loading on by one unit (a time step, or an increment held to balance) with the
  // lateral boundary holding `pressure` (Pa) at every step; returns whether a history row is due.
  virtual bool advance(Simulation& sim, const Platens& platens, LateralBoundary& lateral, double pressure) = 0;
  virtual std::int64_t increments() const { return 0; }             // accepted increments
  virtual std::int64_t unbalanced_increments() const { return 0; }  // ... accepted after max_hold_steps
  virtual void save_state(StateWriter& w) const = 0;
  virtual void load_state(StateReader& r) = 0;
};

// The loading test.loading names; rows every output.history_interval_steps at constant velocity.
std::unique_ptr<AxialLoading> make_axial_loading(const Parameters& p);

}  // namespace dem
