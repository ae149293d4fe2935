// The flat list of sphere-sphere interactions (bonds, broken contacts, and separated neighbour pairs
// kept as a Verlet list with a skin), stored as a structure of arrays sorted by (a, b).
#pragma once

#include "dem/contact_law.hpp"
#include "dem/neighbor_search.hpp"
#include "dem/parameters.hpp"

#include <cstdint>
#include <tuple>
#include <vector>

namespace dem {

struct ContactList {
  std::vector<std::int32_t> a, b;
  std::vector<double> equilibrium_distance;  // D_eq (Section 2.1)
  std::vector<double> kn, ks;                // N/m
  std::vector<double> tensile_force_limit;   // T A_c, N (0 once broken)
  std::vector<double> cohesion_force;        // c A_c, N (0 once broken)
  std::vector<double> tan_phi;
  std::vector<double> point_fraction;        // R_a / (R_a + R_b): where C sits on AB
  std::vector<BondState> state;
  std::vector<Vec3> shear_displacement;      // u_s, on the current contact plane
  std::vector<Vec3> normal;                  // contact normal at the last evaluation
  // Bond moments (effect bond_moments; all zero in the paper's model, set when a bond is born).
  std::vector<double> bending_stiffness;     // k_b, N m/rad
  std::vector<double> twisting_stiffness;    // k_t, N m/rad
  std::vector<double> rim_moment_factor;     // moment-contribution factor / r_c, 1/m (BondRimLoad)
  std::vector<Vec3> bond_moment;             // N m, the rotational springs' moment on B (-this on A)

  // Results of the last force evaluation, gathered onto the spheres afterwards.
  std::vector<Vec3> force_on_b;
  std::vector<Vec3> moment_direction;        // n x (shear force on A); torque on A = arm_a * this
  std::vector<double> arm_a, arm_b;
  std::vector<double> normal_force;          // F_n, compression positive
  std::vector<FailureMode> failure;          // failure in the last step

  // Every per-contact field, in checkpoint order: clear, reserve, copy and the checkpoint derive
  // from this one list, so a new field is declared in the struct and here, nowhere else.
  static constexpr auto fields() {
    return std::make_tuple(&ContactList::a, &ContactList::b, &ContactList::equilibrium_distance, &ContactList::kn,
                           &ContactList::ks, &ContactList::tensile_force_limit, &ContactList::cohesion_force,
                           &ContactList::tan_phi, &ContactList::point_fraction, &ContactList::state,
                           &ContactList::shear_displacement, &ContactList::normal,
                           &ContactList::bending_stiffness, &ContactList::twisting_stiffness,
                           &ContactList::rim_moment_factor, &ContactList::bond_moment, &ContactList::force_on_b,
                           &ContactList::moment_direction, &ContactList::arm_a, &ContactList::arm_b,
                           &ContactList::normal_force, &ContactList::failure);
  }
  // f(field) for each per-contact vector of `list` (a ContactList, const or not).
  template <class List, class F>
  static void for_each_field(List& list, F&& f) {
    std::apply([&](auto... field) { (f(list.*field), ...); }, fields());
  }
  // f(field of `to`, same field of `from`) for each per-contact vector.
  template <class F>
  static void for_each_field_pair(ContactList& to, const ContactList& from, F&& f) {
    std::apply([&](auto... field) { (f(to.*field, from.*field), ...); }, fields());
  }

  std::size_t size() const { return a.size(); }
  void clear();
  void reserve(std::size_t n);
  // Appends a contact whose properties follow from the contact parameters and its state.
  void add(const ContactParameters& p, const Particles& s, std::int32_t i, std::int32_t j,
           double equilibrium_distance, BondState state);
  // Appends contact k of another list with its whole history.
  void add_copy(const ContactList& other, std::size_t k);
  std::size_t count(BondState s) const;
};

// Section 2.1: every pair closer than lambda (R_a + R_b) is bonded with D_eq equal to its present
// distance, which makes the packed state the zero-stress state.
ContactList bond_within_interaction_range(const ContactParameters& p, const Particles& s);

// Rebuilds the Verlet list: keeps every existing contact's history, drops separated pairs that are
// now out of reach, and adds the new neighbour pairs as separated candidates.
ContactList merge_neighbours(const ContactList& old, const std::vector<PairIndex>& pairs,
                             const ContactParameters& p, const Particles& s);

}  // namespace dem
