// Rolling resistance at unbonded contacts. In the paper's model (Sections 2.1-2.3) a broken bond
// keeps a normal spring and Coulomb friction at a point, and nothing resists the rolling of its
// spheres on each other: spheres roll where the angular, interlocked grains of a broken rock
// cannot, which keeps the residual friction and the rise of strength with confinement of
// bonded-sphere models low, and the calibration of issue 12 reaches an envelope slope of 7-9 where
// Lac du Bonnet's is 11.2. Rolling resistance is the standard stand-in for grain shape (Iwashita & Oda
// 1998; Jiang et al. 2005; PFC's rolling resistance linear model): each unbonded contact in
// compression carries a rolling moment from a spring k_r = f_r K_s R_r^2, R_r = R_A R_B / (R_A + R_B),
// that slips at |M_r| = mu_r R_r F_n (advance_rolling_moment, slip_rolling_moment in
// contact_law.hpp). Bonds are untouched (their moments are the bond_moments effect); a bond that
// breaks starts to resist rolling from a zero moment, and a contact that opens loses its moment.
// Measured (verification/envelope_sweep.py --tag rolling): it does not steepen this model's
// envelope, whose peak is the tensile failure of bonds (Sec. 5: no bond fails in shear before the
// peak at 0-30 MPa), so the broken contacts' resistance acts after the peak.
#include "dem/effects.hpp"

namespace dem {

namespace {
class RollingResistance : public Effect {
public:
  std::string name() const override { return "rolling_resistance"; }
  std::vector<EffectKey> keys() const override {
    return {{"rolling_friction", 0.0, 1.0, 0.0, 1.0,
             "mu_r: an unbonded contact's rolling moment slips at mu_r R_r F_n, R_r = R_A R_B / (R_A + R_B) (0: none)"},
            {"rolling_stiffness_factor", 1e-3, 100.0, 1.0, 1.0,
             "f_r: the rolling spring k_r = f_r K_s R_r^2 (1: PFC's rolling resistance linear model)"}};
  }
  std::string models() const override {
    return "rolling resistance of broken and late contacts (grain shape and interlocking that spheres lack)";
  }
  std::string signature() const override {
    return "a slower fall after the peak, not a higher one (calibrated LdB set, default specimen, mu_r 0.1-0.6: peaks at "
           "0-30 MPa -2% to +4% from mu_r 0's, envelope slope 7.7 -> 7.9-8.0; ram strain from the peak to 80% of it "
           "0.0004-0.0022 -> 0.0005-0.0055); nothing before the first bond breaks; two spheres: moment 2 k_r theta under "
           "a counter-rotation theta, up to mu_r R_r F_n";
  }
  std::string test() const override { return "tests/test_effects.cpp: Effects.RollingResistance*"; }
  bool active(const EffectSettings& s) const override { return s["rolling_friction"] > 0.0; }

  void on_bonded(const EffectSettings& s, const Parameters&, const Particles&, ContactList& c) const override {
    c.enable_bond_moments();
    c.rolling_friction = s["rolling_friction"];
    c.rolling_stiffness_factor = s["rolling_stiffness_factor"];
  }
};
}  // namespace

std::unique_ptr<Effect> make_rolling_resistance() { return std::make_unique<RollingResistance>(); }

}  // namespace dem
