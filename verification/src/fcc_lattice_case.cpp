#include "verification/fcc_lattice_case.hpp"

#include "dem/contact_list.hpp"
#include "dem/packing.hpp"
#include "dem/simulation.hpp"

#include <cmath>

namespace verification {

using namespace dem;

LatticeResult strain_lattice(double ks_kn, const Eigen::Matrix3d& strain, int relax_steps) {
  const double r = 0.5e-3;
  const int n = 6;
  Particles s = fcc_block(r, n, n, n);
  s.set_masses(2650, 1);
  const double a = 2.0 * std::sqrt(2.0) * r;
  // Centre the block on the origin: small coordinates, small round-off in the position updates.
  for (Vec3& x : s.position) x -= Vec3::Constant(0.5 * (n - 0.5) * a);
  s.reference_position = s.position;
  const Vec3 centre = Vec3::Zero();
  const double half = 0.5 * (n - 0.5) * a;
  std::vector<int> interior;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 d = (s.position[i] - centre).cwiseAbs();
    const bool inside = d.maxCoeff() < half - 1.01 * a;  // more than one cell from every face
    s.prescribed[i] = inside ? 0 : 1;
    if (d.maxCoeff() < half - 1.6 * a) interior.push_back(static_cast<int>(i));
  }
  Parameters p;
  p.contact.ks_kn = ks_kn;
  p.integration.local_damping = 0.7;
  ContactList c = bond_within_interaction_range(p.contact, s);
  Simulation sim(std::move(s), std::move(c), p);
  // Ramp the boundary along the affine path, then hold and relax.
  const int ramp = 200;
  const double dt = sim.time_step();
  Particles& q = sim.particles();
  for (int k = 0; k < ramp; ++k) {
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.prescribed[i]) q.velocity[i] = strain * (q.reference_position[i] - centre) / (ramp * dt);
    sim.step();
  }
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q.prescribed[i]) q.velocity[i].setZero();
  sim.run(relax_steps);

  LatticeResult out;
  out.stress.setZero();
  out.max_interior_force = 0.0;
  const ContactList& cl = sim.contacts();
  out.max_bond_force = 0.0;
  for (std::size_t k = 0; k < cl.size(); ++k) out.max_bond_force = std::max(out.max_bond_force, cl.force_on_b[k].norm());
  const double volume = a * a * a / 4.0 * (1.0 + strain.trace());  // per sphere, deformed
  std::vector<char> is_interior(q.size(), 0);
  for (int i : interior) is_interior[i] = 1;
  for (std::size_t k = 0; k < cl.size(); ++k) {
    if (cl.state[k] != BondState::bonded) continue;
    const int ia = cl.a[k], ib = cl.b[k];
    const Vec3 l = q.position[ib] - q.position[ia];
    const Eigen::Matrix3d w = -0.5 * l * cl.force_on_b[k].transpose();  // half to each sphere
    if (is_interior[ia]) out.stress += w;
    if (is_interior[ib]) out.stress += w;
  }
  out.stress /= volume * interior.size();
  for (int i : interior) out.max_interior_force = std::max(out.max_interior_force, q.force[i].norm());
  return out;
}


}  // namespace verification
