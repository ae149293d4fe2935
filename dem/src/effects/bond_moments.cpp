// Rolling and twisting resistance at bonds. The paper's bond (Sections 2.1-2.3) is a point: it
// carries a normal and a shear force and no moment, so two bonded spheres roll on each other
// freely. Grain contacts in rock are cemented over an area, and bonded-particle models of rock
// (Potyondy & Cundall 2004, the parallel bond) give the bond a bending and a twisting stiffness
// and let the moments load the bond's rim; the literature offers them as a lever for the low
// ratio of unconfined to tensile strength of bonded spheres. Measured here with the paper's T and
// c (verification/results/effects_study.md) the rim stress of bending lowers that ratio instead:
// the strengths must be recalibrated with the moments on.
//
// Each bond is taken as the short beam its normal spring already implies: K_n = pi E_c D_eq / 4
// (Section 4.1) is E_c A / L for a cylinder of diameter and length D_eq, so the same cylinder's
// bending and twisting stiffnesses are
//   k_b = beta_b E_c I / L = beta_b K_n D_eq^2 / 16      (I = pi D_eq^4 / 64)
//   k_t = beta_t G J / L   = beta_t K_s D_eq^2 / 8       (J = 2 I, G A / L = K_s)
// with beta_b, beta_t the input's factors (1: the beam). The moments enter the strength checks as
// stresses at the rim of the paper's contact area A_c (Eq. 4, radius r_c = (R_A + R_B) / 2), times
// the moment-contribution factor (BondRimLoad in contact_law.hpp). A broken bond loses its moments.
#include "dem/effects.hpp"

namespace dem {

namespace {
class BondMoments : public Effect {
public:
  std::string name() const override { return "bond_moments"; }
  std::vector<EffectKey> keys() const override {
    return {{"bending_stiffness_factor", 0.0, 100.0, 0.0, 1.0,
             "beta_b: k_b = beta_b K_n D_eq^2 / 16, the bending (rolling) spring of a bond (0: none; 1: a beam of the bond's section)"},
            {"twisting_stiffness_factor", 0.0, 100.0, 0.0, 1.0,
             "beta_t: k_t = beta_t K_s D_eq^2 / 8, the twisting spring of a bond (0: none; 1: a beam of the bond's section)"},
            {"moment_contribution", 0.0, 1.0, 1.0, 1.0,
             "how much of the bending (twisting) moment's rim stress counts against T (c) in Eqs. 4-5 (0: moments never break a bond)"}};
  }
  std::string models() const override {
    return "bending and twisting springs at bonds whose moments load the bond's rim (rolling and twisting resistance, parallel bond)";
  }
  std::string signature() const override {
    return "a stiffer, less dilatant specimen (default specimen, beta 1: E 85 -> 92 GPa, nu 0.29 -> 0.22); with the "
           "paper's T and c a weaker one (UCS 111 -> 68 MPa, UCS / sigma_t 4.4 -> 2.9: bending breaks the rims); "
           "two spheres: moment = -(k_b + K_s l^2) theta in bending, -k_t theta in twist";
  }
  std::string test() const override { return "tests/test_effects.cpp: Effects.BondMoments*"; }
  bool active(const EffectSettings& s) const override {
    return s["bending_stiffness_factor"] > 0.0 || s["twisting_stiffness_factor"] > 0.0;
  }

  void on_bonded(const EffectSettings& s, const Parameters&, const Particles& p, ContactList& c) const override {
    const double beta_b = s["bending_stiffness_factor"], beta_t = s["twisting_stiffness_factor"];
    const double contribution = s["moment_contribution"];
    c.enable_bond_moments();
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.state[k] != BondState::bonded) continue;
      const double d2 = c.equilibrium_distance[k] * c.equilibrium_distance[k];
      c.bending_stiffness[k] = beta_b * c.kn(k) * d2 / 16.0;
      c.twisting_stiffness[k] = beta_t * c.ks(k) * d2 / 8.0;
      c.rim_moment_factor[k] = contribution / (0.5 * (p.radius[c.a[k]] + p.radius[c.b[k]]));
    }
  }
};
}  // namespace

std::unique_ptr<Effect> make_bond_moments() { return std::make_unique<BondMoments>(); }

}  // namespace dem
