// Bond-strength heterogeneity: rock's grain contacts are not equally strong. Each bond's tensile
// strength T and cohesion c (Eqs. 4-5) are multiplied by one factor w drawn from a Weibull
// distribution of modulus m scaled to unit mean, w = (-ln(1 - u))^(1/m) / Gamma(1 + 1/m), so the
// specimen's mean strengths stay the input's; one factor for both, since a weak cement is weak in
// tension and in shear. The coefficient of variation is sqrt(Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1)
// (m = 3: 0.36; m = 10: 0.12). Or from a log-normal law of unit mean and coefficient of variation
// v, w = exp(sigma z - sigma^2 / 2) with sigma^2 = ln(1 + v^2) and z a standard normal deviate
// (Box-Muller, two uniforms per bond). The weak bonds break first: cracking starts earlier and the
// peak is rounded.
#include "dem/effects.hpp"

#include <cmath>

namespace dem {

namespace {
class BondStrengthHeterogeneity : public Effect {
public:
  std::string name() const override { return "bond_strength"; }
  std::vector<EffectKey> keys() const override {
    return {{"weibull_modulus", 0.0, 100.0, 0.0, 1.0, "Weibull modulus m of the per-bond strength factor (0: off, uniform strengths)"},
            {"lognormal_cv", 0.0, 10.0, 0.0, 1.0, "coefficient of variation of a log-normal per-bond strength factor (0: off; instead of weibull_modulus)"},
            {"seed", 0.0, 2147483647.0, 1.0, 1.0, "random seed of the draw (one factor per bond, in bond order)", true}};
  }
  std::string models() const override {
    return "per-bond T and c scaled by one Weibull (or log-normal) factor of unit mean (bond-strength heterogeneity)";
  }
  std::string signature() const override {
    return "crack initiation at a lower stress, a rounder peak; the drawn factors' mean 1 and CV as the Weibull (log-normal) law";
  }
  std::string test() const override { return "tests/test_effects.cpp: Effects.BondStrength*"; }
  bool active(const EffectSettings& s) const override { return s["weibull_modulus"] > 0.0 || s["lognormal_cv"] > 0.0; }
  std::string invalid(const EffectSettings& s, const Parameters&) const override {
    if (s["weibull_modulus"] > 0.0 && s["lognormal_cv"] > 0.0)
      return "effects.bond_strength: give weibull_modulus or lognormal_cv, not both";
    return "";
  }

  void on_bonded(const EffectSettings& s, const Parameters&, const Particles&, ContactList& c) const override {
    const double m = s["weibull_modulus"], cv = s["lognormal_cv"];
    const double scale = m > 0.0 ? 1.0 / std::tgamma(1.0 + 1.0 / m) : 0.0;
    const double sigma = std::sqrt(std::log1p(cv * cv));
    EffectRandom random(static_cast<std::uint64_t>(s["seed"]));
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.state[k] != BondState::bonded) continue;
      double w;
      if (m > 0.0) {
        w = scale * std::pow(-std::log1p(-random.uniform()), 1.0 / m);
      } else {
        const double u1 = random.uniform(), u2 = random.uniform();
        const double z = std::sqrt(-2.0 * std::log1p(-u1)) * std::cos(2.0 * pi * u2);
        w = std::exp(sigma * z - 0.5 * sigma * sigma);
      }
      c.tensile_force_limit[k] *= w;
      c.cohesion_force[k] *= w;
    }
  }
};
}  // namespace

std::unique_ptr<Effect> make_bond_strength_heterogeneity() { return std::make_unique<BondStrengthHeterogeneity>(); }

}  // namespace dem
