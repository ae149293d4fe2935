// Pre-existing microcracks: granite out of the ground carries grain-boundary cracks opened by
// stress relief. A fraction of the bonds start broken in tension (cohesionless: no tension, no
// cohesion, friction phi, Section 2.3) with their faces apart by a gap g = e D_0, e drawn uniformly
// on [0, max_gap_strain] and D_0 the bond's length: the crack carries nothing until its spheres
// approach by g (D_eq = D_0 - g), then compression with K_n = pi E_c D_eq / 4 of that D_eq (Sec.
// 4.1, as for every contact): (1 - e) times the intact bond's. Before commit c3d846b the intact
// bond's K_n was kept; that difference of at most max_gap_strain in K_n is enough to give a
// 300-sphere specimen another realization (README, "The measured-data loop"). Under load the cracks close
// one by one: the stress-strain curve starts soft and concave and stiffens towards the intact
// modulus (the "crack-closure" toe of laboratory curves on granite), and confinement closes them
// before axial loading starts.
#include "dem/effects.hpp"

namespace dem {

namespace {
class Microcracks : public Effect {
public:
  std::string name() const override { return "microcracks"; }
  std::vector<EffectKey> keys() const override {
    return {{"fraction", 0.0, 1.0, 0.0, 1.0, "fraction of the bonds that start as open cracks (0: off)"},
            {"max_gap_strain", 0.0, 0.05, 1e-4, 1.0, "crack opening over bond length, drawn uniformly on [0, this]"},
            {"seed", 0.0, 2147483647.0, 1.0, 1.0, "random seed of which bonds are cracked and their gaps", true}};
  }
  std::string models() const override {
    return "a fraction of bonds start broken with an opening gap that closes under compression (pre-existing microcracks)";
  }
  std::string signature() const override {
    return "a concave toe in unconfined compression (initial E below the intact E, recovering as cracks close); "
           "confinement closes the gaps first and removes the toe";
  }
  std::string test() const override { return "tests/test_effects.cpp: Effects.Microcracks*"; }
  bool active(const EffectSettings& s) const override { return s["fraction"] > 0.0; }

  void on_bonded(const EffectSettings& s, const Parameters&, const Particles&, ContactList& c) const override {
    const double fraction = s["fraction"], max_gap = s["max_gap_strain"];
    EffectRandom random(static_cast<std::uint64_t>(s["seed"]));
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.state[k] != BondState::bonded) continue;
      const double pick = random.uniform(), gap = random.uniform() * max_gap;  // two draws per bond, always
      if (pick >= fraction) continue;
      c.state[k] = BondState::cohesionless;
      c.tensile_force_limit[k] = 0.0;
      c.cohesion_force[k] = 0.0;
      c.equilibrium_distance[k] *= 1.0 - gap;
    }
  }
};
}  // namespace

std::unique_ptr<Effect> make_microcracks() { return std::make_unique<Microcracks>(); }

}  // namespace dem
