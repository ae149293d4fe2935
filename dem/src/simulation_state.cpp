// Simulation::save_state / load_state (dem/simulation.hpp): checkpoint blocks in a fixed order.
#include "dem/simulation.hpp"

namespace dem {

namespace {

template <class IO, class P>
void particles_io(IO& io, P& s) {
  io.tag("particles");
  io.values(s.position);
  io.values(s.velocity);
  io.values(s.angular_velocity);
  io.values(s.force);
  io.values(s.torque);
  io.values(s.reference_position);
  io.values(s.radius);
  io.values(s.mass);
  io.values(s.inertia);
  io.values(s.prescribed);
  io.values(s.broken_bonds);
}

template <class IO, class C>
void contacts_io(IO& io, C& c) {
  // v2: the bond-moment fields only with bond moments; v3: K_n, K_s, tan(phi) derived; v4: the
  // arms and F_n derived from the distance (issue 14); v5: the rolling resistance's constants
  io.tag("contacts.v5");
  io.value(c.bond_moment_springs);
  io.value(c.rolling_friction);
  io.value(c.rolling_stiffness_factor);
  ContactList::for_each_field(c, [&io](auto& v) { io.values(v); });
}

template <class IO, class W>
void wall_io(IO& io, W& w) {
  io.tag("wall");
  io.value(w.shape);
  io.value(w.point);
  io.value(w.normal);
  io.value(w.radius);
  io.value(w.velocity);
  io.value(w.radial_velocity);
  io.value(w.friction);
  io.value(w.E_c);
  io.value(w.ks_kn);
  io.values(w.surface_offset);
  io.values(w.surface_rate);
  io.values(w.relief);
  io.value(w.record_forces);
  io.values(w.force_from_particle);
  io.values(w.contact_point);
  io.values(w.shear_displacement);
  io.values(w.glue_distance);
  io.value(w.glue_shear);
  io.values(w.candidates);
  io.value(w.force_on_wall);
  io.value(w.normal_force_sum);
  io.value(w.n_contacts);
}

template <class IO, class E>
void failure_io(IO& io, E& e) {
  io.value(e.step);
  io.value(e.time);
  io.value(e.a);
  io.value(e.b);
  io.value(e.mode);
  io.value(e.position);
}

}  // namespace

// The Verlet bookkeeping and the clock (private members of Simulation).
template <class IO, class S>
void clock_io(IO& io, S& sim) {
  io.tag("clock");
  io.values(sim.position_at_rebuild_);
  io.value(sim.max_displacement2_);
  io.value(sim.wall_travel_);
  io.value(sim.dt_);
  io.value(sim.auto_time_step_);
  io.value(sim.time_);
  io.value(sim.step_);
  io.value(sim.n_rebuilds_);
}

void Simulation::save_state(StateWriter& io) const {
  particles_io(io, particles_);
  contacts_io(io, contacts_);
  io.tag("walls");
  io.value(static_cast<std::uint64_t>(walls_.size()));
  for (const Wall& w : walls_) wall_io(io, w);
  clock_io(io, *this);
  io.tag("failures");
  io.value(static_cast<std::uint64_t>(failures_.size()));
  for (const FailureEvent& e : failures_) failure_io(io, e);
  for (const std::int64_t n : failure_counts_) io.value(n);
}

void Simulation::load_state(StateReader& io) {
  Particles s;
  particles_io(io, s);
  if (s.size() != particles_.size())
    throw std::runtime_error("checkpoint: it holds " + std::to_string(s.size()) + " particles, the specimen " +
                             std::to_string(particles_.size()));
  particles_ = std::move(s);
  contacts_io(io, contacts_);
  io.tag("walls");
  std::uint64_t n_walls = 0;
  io.value(n_walls);
  if (n_walls > 64) throw std::runtime_error("checkpoint: corrupt wall count");
  walls_.assign(n_walls, Wall{});
  for (Wall& w : walls_) wall_io(io, w);
  clock_io(io, *this);
  io.tag("failures");
  std::uint64_t n_failures = 0;
  io.value(n_failures);
  if (n_failures > (std::uint64_t(1) << 32)) throw std::runtime_error("checkpoint: corrupt failure count");
  failures_.resize(n_failures);
  for (FailureEvent& e : failures_) failure_io(io, e);
  for (std::int64_t& n : failure_counts_) io.value(n);
  find_bond_moments();
  build_adjacency();
}

}  // namespace dem
