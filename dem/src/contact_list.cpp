#include "dem/contact_list.hpp"

#include <algorithm>

namespace dem {

void ContactList::clear() {
  for_each_field(*this, [](auto& v) { v.clear(); });
}

void ContactList::reserve(std::size_t n) {
  for_each_field(*this, [n](auto& v) { v.reserve(n); });
}

void ContactList::add(const ContactParameters& p, const Particles& s, std::int32_t i, std::int32_t j,
                      double d_eq, BondState st) {
  const ContactProperties c = contact_properties(p, s.radius[i], s.radius[j], d_eq, st);
  a.push_back(i);
  b.push_back(j);
  equilibrium_distance.push_back(d_eq);
  kn.push_back(c.kn);
  ks.push_back(c.ks);
  tensile_force_limit.push_back(c.tensile_force_limit);
  cohesion_force.push_back(c.cohesion_force);
  tan_phi.push_back(c.tan_phi);
  point_fraction.push_back(contact_point_fraction(s.radius[i], s.radius[j]));
  state.push_back(st);
  shear_displacement.push_back(Vec3::Zero());
  normal.push_back((s.position[j] - s.position[i]).normalized());
  bending_stiffness.push_back(0.0);
  twisting_stiffness.push_back(0.0);
  rim_moment_factor.push_back(0.0);
  bond_moment.push_back(Vec3::Zero());
  force_on_b.push_back(Vec3::Zero());
  moment_direction.push_back(Vec3::Zero());
  arm_a.push_back(0.0);
  arm_b.push_back(0.0);
  normal_force.push_back(0.0);
  failure.push_back(FailureMode::none);
}

void ContactList::add_copy(const ContactList& o, std::size_t k) {
  for_each_field_pair(*this, o, [k](auto& to, const auto& from) { to.push_back(from[k]); });
  failure.back() = FailureMode::none;  // a failure is an event of the step it happened in
}

std::size_t ContactList::count(BondState s) const {
  return static_cast<std::size_t>(std::count(state.begin(), state.end(), s));
}

ContactList bond_within_interaction_range(const ContactParameters& p, const Particles& s) {
  const std::vector<PairIndex> pairs = find_pairs(s.position, s.radius, p.interaction_range, 0.0);
  ContactList c;
  c.reserve(pairs.size());
  for (const PairIndex& pr : pairs) {
    const double d = (s.position[pr.b] - s.position[pr.a]).norm();
    c.add(p, s, pr.a, pr.b, d, BondState::bonded);
  }
  return c;
}

ContactList merge_neighbours(const ContactList& old, const std::vector<PairIndex>& pairs,
                             const ContactParameters& p, const Particles& s) {
  ContactList out;
  out.reserve(std::max(old.size(), pairs.size()) + 16);
  std::size_t i = 0, k = 0;
  while (i < old.size() || k < pairs.size()) {
    const bool take_old =
        k == pairs.size() ||
        (i < old.size() && (old.a[i] < pairs[k].a || (old.a[i] == pairs[k].a && old.b[i] <= pairs[k].b)));
    if (take_old) {
      const bool same = k < pairs.size() && old.a[i] == pairs[k].a && old.b[i] == pairs[k].b;
      // An existing contact survives if it is still a neighbour pair or still carries force.
      if (same || old.state[i] != BondState::separated) out.add_copy(old, i);
      if (same) ++k;
      ++i;
    } else {
      const PairIndex pr = pairs[k++];
      const double d_new = new_contact_equilibrium_distance(p, s.radius[pr.a], s.radius[pr.b]);
      out.add(p, s, pr.a, pr.b, d_new, BondState::separated);
    }
  }
  return out;
}

}  // namespace dem
