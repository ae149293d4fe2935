// The explicit DEM engine: one step is
//   contact forces (Eqs. 1-5, in parallel over the flat contact list)
//   -> gather onto spheres with Eq. 3 moments (and the bond moments of effect bond_moments) (in parallel over spheres, fixed order: results do not
//      depend on the number of threads, nor on how work_split.hpp shares the loops among them)
//   -> walls -> external force hooks (membrane, servo, ...) -> leapfrog integration with optional
//      local damping -> failure log -> Verlet-list refresh when some sphere moved half a skin.
// Laboratory protocols (dem/laboratory_test.hpp) drive it through walls, hooks and step().
#pragma once

#include "dem/contact_list.hpp"
#include "dem/parameters.hpp"
#include "dem/particles.hpp"
#include "dem/state_io.hpp"
#include "dem/wall.hpp"
#include "dem/work_split.hpp"

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

// Thrown when the integration blows up; the message says what and what to change.
struct InstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FailureEvent {
  std::int64_t step;
  double time;        // s
  std::int32_t a, b;  // particles
  FailureMode mode;
  Vec3 position;      // contact point, m
};

struct Energy {
  double translational = 0.0;  // J
  double rotational = 0.0;
  double normal_spring = 0.0;  // 1/2 K_n (D_eq - d)^2 over contacts carrying force
  double shear_spring = 0.0;   // 1/2 |F_s|^2 / K_s
  double bond_moment_spring = 0.0;  // 1/2 |M_b|^2 / k_b + 1/2 M_t^2 / k_t (effect bond_moments)
  double rolling_spring = 0.0;      // 1/2 |M_r|^2 / k_r (effect rolling_resistance)
  double total() const {
    return translational + rotational + normal_spring + shear_spring + bond_moment_spring + rolling_spring;
  }
};

struct StepTimers {
  double force_s = 0.0;        // contact law and gather
  double integration_s = 0.0;  // walls, hooks, integration, failure log
  double neighbour_s = 0.0;    // Verlet-list rebuilds
};

class Simulation;

// A force applied at a fixed point of every step, after contacts and walls (a LAMMPS "fix").
struct ForceHook {
  virtual ~ForceHook() = default;
  virtual void apply(Simulation& sim) = 0;
};

class Simulation {
public:
  Simulation(Particles particles, ContactList contacts, const Parameters& parameters);

  void step();
  void run(std::int64_t n_steps) {
    for (std::int64_t i = 0; i < n_steps; ++i) step();
  }

  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  const ContactList& contacts() const { return contacts_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::size_t add_wall(Wall w);
  // Moves a plane wall by `d` at once (displacement-controlled loading); counted for the Verlet list.
  void translate_wall(std::size_t w, const Vec3& d);
  void add_hook(std::shared_ptr<ForceHook> hook) { hooks_.push_back(std::move(hook)); }
  const Parameters& parameters() const { return parameters_; }

  double time_step() const { return dt_; }
  void set_time_step(double dt) {
    dt_ = dt;
    auto_time_step_ = false;
  }
  // Critical time step estimate: min over spheres of sqrt(2 m / sum K) (translation, Gershgorin
  // bound of the stiffness matrix) and its rotational counterpart; contacts in the Verlet list are
  // counted whether touching or not, so late contacts cannot make the step unstable.
  double critical_time_step() const;
  void update_time_step() { dt_ = parameters_.integration.timestep_safety * critical_time_step(); }

  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }

  const std::vector<FailureEvent>& failures() const { return failures_; }
  std::int64_t n_failures(FailureMode m) const { return failure_counts_[static_cast<int>(m)]; }
  std::size_t n_bonds() const { return contacts_.count(BondState::bonded); }

  Energy energy() const;
  // Mean |net force| over spheres divided by mean |contact force| over force-carrying contacts.
  double unbalanced_force_ratio() const;
  // Largest (D_eq - d) / D_eq over contacts in compression in the last step.
  double max_contact_strain() const;
  double mean_coordination() const;  // force-carrying contacts per sphere

  // Rebuilds the Verlet list, wall candidates and sphere-contact adjacency now.
  void refresh_neighbours();


  // Checkpoints: everything a step reads (particles, contacts with their history, walls, Verlet
  // bookkeeping, clock, failure log). Hooks keep their own state; the loading protocol saves them.
  void save_state(StateWriter& w) const;
  // Replaces this simulation's state with a saved one; parameters stay those of the constructor.
  void load_state(StateReader& r);

  // The vectorised fast path of the contact law (contact_kernel.hpp), on by default; off runs
  // the full law on every contact (the reference the kernel is tested against, and a benchmark).
  void set_contact_kernel(bool on) { contact_kernel_ = on; }

  const StepTimers& timers() const { return timers_; }
  void reset_timers() { timers_ = StepTimers{}; }
  std::int64_t n_neighbour_rebuilds() const { return n_rebuilds_; }
  // How the step's parallel loops are split among the threads now (work_split.hpp).
  const WorkSplit& contact_split() const { return contact_split_; }
  const WorkSplit& sphere_split() const { return sphere_split_; }

private:
  template <class IO, class S>
  friend void clock_io(IO& io, S& sim);  // checkpoints (simulation_state.cpp)
  void compute_contact_forces();
  void gather_forces();
  void integrate();
  void log_failures();
  void build_adjacency();
  void find_bond_moments();  // sets bond_moments_ and rolling_ from the contacts' rotational springs
  // k_r = f_r K_s R_r^2 of contact k (effect rolling_resistance, contact_law.hpp).
  double rolling_stiffness(std::size_t k) const {
    return dem::rolling_stiffness(contacts_.rolling_stiffness_factor, contacts_.ks(k),
                                  rolling_radius(particles_.radius[contacts_.a[k]], particles_.radius[contacts_.b[k]]));
  }
  void check_stability() const;

  Parameters parameters_;
  Particles particles_;
  ContactList contacts_;
  std::vector<Wall> walls_;
  std::vector<std::shared_ptr<ForceHook>> hooks_;

  // Sphere -> contacts, compressed rows; entry = contact index * 2 + (1 if the sphere is b).
  std::vector<std::int32_t> adjacency_start_;
  std::vector<std::int32_t> adjacency_;

  std::vector<Vec3> position_at_rebuild_;
  double skin_ = 0.0;
  double max_displacement2_ = 0.0;
  double wall_travel_ = 0.0;

  double dt_ = 0.0;
  bool auto_time_step_ = true;  // re-estimate the step at every neighbour rebuild
  double time_ = 0.0;
  std::int64_t step_ = 0;
  bool overlap_exceeded_ = false;
  bool any_failure_ = false;
  bool non_finite_ = false;
  double max_step_displacement2_ = 0.0;
  double r_min_ = 0.0;
  bool contact_kernel_ = true;
  bool bond_moments_ = false;  // some bond has a bending or twisting spring (effect bond_moments)
  bool rolling_ = false;       // unbonded contacts resist rolling (effect rolling_resistance)
  std::vector<std::uint8_t> needs_full_law_;  // per contact, from the kernel
  // How the threads share the contact loop, and the gather and integration (one split for both,
  // so a sphere's force is summed and integrated on the same core), each sized by their speeds.
  WorkSplit contact_split_, sphere_split_;

  std::vector<FailureEvent> failures_;
  std::int64_t failure_counts_[4] = {0, 0, 0, 0};
  StepTimers timers_;
  std::int64_t n_rebuilds_ = 0;
};

}  // namespace dem
