#include "dem/platens.hpp"

#include "dem/test_protocol.hpp"

#include <algorithm>
#include <stdexcept>

namespace dem {

Platens add_platens(Simulation& sim, const Parameters& p, double mean_radius, const DeformablePlatenFactory& deformable) {
  const Particles& s = sim.particles();
  double z_lo = 1e300, z_hi = -1e300;
  for (std::size_t i = 0; i < s.size(); ++i) {
    z_lo = std::min(z_lo, s.position[i].z() - s.radius[i]);
    z_hi = std::max(z_hi, s.position[i].z() + s.radius[i]);
  }
  const double e = p.contact.E_c, a = p.contact.ks_kn, mu = p.platens.friction;
  Wall bottom = make_plane(Vec3(0, 0, z_lo), Vec3::UnitZ(), e, a, mu);
  Wall top = make_plane(Vec3(0, 0, z_hi), -Vec3::UnitZ(), e, a, mu);
  using Interface = PlatenParameters::Interface;
  const bool tension = test_protocol(p.test.type).glued_platens;
  if (tension || p.platens.interface != Interface::sliding) {  // Section 4.4: the interface must not fail
    const double reach = (p.contact.interaction_range - 1.0) * mean_radius;
    bottom.glue(s, reach);
    top.glue(s, reach);
    bottom.glue_shear = top.glue_shear = tension || p.platens.interface == Interface::glued;
  }
  Platens platens;
  platens.bottom = sim.add_wall(std::move(bottom));
  platens.top = sim.add_wall(std::move(top));
  if (p.platens.type == PlatenKind::fem) {
    if (!deformable) throw std::runtime_error("platens.type: fem needs the FEM coupling, which this program does not link");
    for (const std::size_t w : {platens.bottom, platens.top}) {
      platens.hooks.push_back(deformable(sim, w, p));
      sim.add_hook(platens.hooks.back());
    }
  }
  return platens;
}

}  // namespace dem
