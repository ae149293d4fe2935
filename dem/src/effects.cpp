#include "dem/effects.hpp"

#include <random>
#include <stdexcept>

namespace dem {

// One line per effect (each defined in its own file in dem/src/effects/).
std::unique_ptr<Effect> make_bond_strength_heterogeneity();
std::unique_ptr<Effect> make_microcracks();
std::unique_ptr<Effect> make_machine_compliance();
std::unique_ptr<Effect> make_end_non_flatness();
std::unique_ptr<Effect> make_end_friction();
std::unique_ptr<Effect> make_bond_moments();
std::unique_ptr<Effect> make_rolling_resistance();

const std::vector<std::unique_ptr<Effect>>& effect_catalogue() {
  static const std::vector<std::unique_ptr<Effect>> all = [] {
    std::vector<std::unique_ptr<Effect>> v;
    v.push_back(make_bond_strength_heterogeneity());
    v.push_back(make_microcracks());
    v.push_back(make_machine_compliance());
    v.push_back(make_end_non_flatness());
    v.push_back(make_end_friction());
    v.push_back(make_bond_moments());
    v.push_back(make_rolling_resistance());
    return v;
  }();
  return all;
}

double EffectSettings::operator[](const std::string& key) const {
  for (const EffectKey& k : keys_) {
    if (k.name != key) continue;
    const auto it = p_.effects.find(effect_ + "." + key);
    return it != p_.effects.end() ? it->second : k.default_value * k.to_si;
  }
  throw std::logic_error("effect " + effect_ + " has no key " + key);
}

namespace {
template <class Stage>
void for_active(const Parameters& p, Stage&& stage) {
  for (const auto& e : effect_catalogue()) {
    const std::vector<EffectKey> keys = e->keys();
    const EffectSettings s(p, e->name(), keys);
    if (e->active(s)) stage(*e, s);
  }
}
}  // namespace

void effects_on_bonded(const Parameters& p, const Particles& s, ContactList& bonds) {
  for_active(p, [&](const Effect& e, const EffectSettings& v) { e.on_bonded(v, p, s, bonds); });
}

void effects_on_test_setup(const Parameters& p, Simulation& sim, const Platens& platens) {
  for_active(p, [&](const Effect& e, const EffectSettings& v) { e.on_test_setup(v, p, sim, platens); });
}

std::string invalid_effects(const Parameters& p) {
  std::string why;
  for_active(p, [&](const Effect& e, const EffectSettings& v) {
    if (why.empty()) why = e.invalid(v, p);
  });
  return why;
}

std::vector<std::string> active_effects(const Parameters& p) {
  std::vector<std::string> names;
  for_active(p, [&](const Effect& e, const EffectSettings&) { names.push_back(e.name()); });
  return names;
}

struct EffectRandom::Engine {
  std::mt19937_64 rng;
};
EffectRandom::EffectRandom(std::uint64_t seed) : engine_(std::make_unique<Engine>(Engine{std::mt19937_64(seed)})) {}
EffectRandom::~EffectRandom() = default;
double EffectRandom::uniform() { return static_cast<double>(engine_->rng() >> 11) * 0x1.0p-53; }

}  // namespace dem
