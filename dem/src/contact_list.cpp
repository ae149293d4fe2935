#include "dem/contact_list.hpp"

#include <algorithm>

namespace dem {

void ContactList::clear() {
  a.clear(); b.clear(); equilibrium_distance.clear(); kn.clear(); ks.clear();
  tensile_force_limit.clear(); cohesion_force.clear(); tan_phi.clear(); point_fraction.clear(); state.clear();
  shear_displacement.clear(); normal.clear(); force_on_b.clear(); moment_direction.clear();
  arm_a.clear(); arm_b.clear(); normal_force.clear(); failure.clear();
}

void ContactList::reserve(std::size_t n) {
  a.reserve(n); b.reserve(n); equilibrium_distance.reserve(n); kn.reserve(n); ks.reserve(n);
  tensile_force_limit.reserve(n); cohesion_force.reserve(n); tan_phi.reserve(n); point_fraction.reserve(n);
  state.reserve(n);
  shear_displacement.reserve(n); normal.reserve(n); force_on_b.reserve(n); moment_direction.reserve(n);
  arm_a.reserve(n); arm_b.reserve(n); normal_force.reserve(n); failure.reserve(n);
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
  force_on_b.push_back(Vec3::Zero());
  moment_direction.push_back(Vec3::Zero());
  arm_a.push_back(0.0);
  arm_b.push_back(0.0);
  normal_force.push_back(0.0);
  failure.push_back(FailureMode::none);
}

void ContactList::add_copy(const ContactList& o, std::size_t k) {
  a.push_back(o.a[k]);
  b.push_back(o.b[k]);
  equilibrium_distance.push_back(o.equilibrium_distance[k]);
  kn.push_back(o.kn[k]);
  ks.push_back(o.ks[k]);
  tensile_force_limit.push_back(o.tensile_force_limit[k]);
  cohesion_force.push_back(o.cohesion_force[k]);
  tan_phi.push_back(o.tan_phi[k]);
  point_fraction.push_back(o.point_fraction[k]);
  state.push_back(o.state[k]);
  shear_displacement.push_back(o.shear_displacement[k]);
  normal.push_back(o.normal[k]);
  force_on_b.push_back(o.force_on_b[k]);
  moment_direction.push_back(o.moment_direction[k]);
  arm_a.push_back(o.arm_a[k]);
  arm_b.push_back(o.arm_b[k]);
  normal_force.push_back(o.normal_force[k]);
  failure.push_back(FailureMode::none);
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
