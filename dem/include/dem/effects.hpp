// The effect catalogue: mechanisms the base model of the paper lacks, each switched on by its own
// input keys (section `effects`, e.g. `effects.microcracks.fraction`), each off by default so that
// the defaults give the paper's model bit for bit. An effect is a mechanism inside the simulation,
// never a correction applied to output curves; it acts at named stages of a test:
//   bonded      the packing has just been bonded (Section 2.1): the contacts' strengths and states
//               can be changed as they are born (bond-strength heterogeneity, pre-existing cracks)
//   test_setup  the platens and the lateral boundary are in place: an effect can add a force hook
//               or change a wall (machine compliance)
// A new effect is one file in dem/src/effects/ (its keys, its documentation, its stages) and one
// line in the catalogue (dem/src/effects.cpp). `rockdem effects` lists them.
#pragma once

#include "dem/contact_list.hpp"
#include "dem/parameters.hpp"
#include "dem/platens.hpp"
#include "dem/simulation.hpp"

#include <memory>
#include <string>
#include <vector>

namespace dem {

struct EffectKey {
  std::string name;       // input key effects.<effect>.<name>, with its unit in the name
  double lo, hi;          // valid range, in input units
  double default_value;   // in input units; the default leaves the effect off
  double to_si;           // input value * to_si = the SI value the effect reads
  std::string help;
  bool integer = false;   // seeds and counts
};

// The values of one effect's keys in SI (the input's or the defaults).
class EffectSettings {
public:
  EffectSettings(const Parameters& p, std::string effect, const std::vector<EffectKey>& keys)
      : p_(p), effect_(std::move(effect)), keys_(keys) {}
  double operator[](const std::string& key) const;  // SI; throws on a key the effect does not declare

private:
  const Parameters& p_;
  std::string effect_;
  const std::vector<EffectKey>& keys_;
};

class Effect {
public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;       // the input section under effects
  virtual std::vector<EffectKey> keys() const = 0;
  virtual std::string models() const = 0;     // what it models
  virtual std::string signature() const = 0;  // the laboratory observation it produces
  virtual std::string test() const = 0;       // the test that shows it (tests/...)
  virtual std::string other_keys() const { return ""; }  // keys it uses outside its section
  // Whether the input switches it on (the defaults never do).
  virtual bool active(const EffectSettings& s) const = 0;
  // Why the input's values cannot work together (empty: they can); read_parameters reports it.
  virtual std::string invalid(const EffectSettings&, const Parameters&) const { return ""; }

  // Stage bonded: `bonds` were just made from `s` (Section 2.1).
  virtual void on_bonded(const EffectSettings&, const Parameters&, const Particles&, ContactList&) const {}
  // Stage test_setup: the test's platens (and lateral boundary) are in `sim`.
  virtual void on_test_setup(const EffectSettings&, const Parameters&, Simulation&, const Platens&) const {}
};

// Every effect, in the order they act within a stage.
const std::vector<std::unique_ptr<Effect>>& effect_catalogue();

// Runs a stage for every active effect of the input.
void effects_on_bonded(const Parameters& p, const Particles& s, ContactList& bonds);
void effects_on_test_setup(const Parameters& p, Simulation& sim, const Platens& platens);

// The names of the active effects of the input (reported in summary.json).
std::vector<std::string> active_effects(const Parameters& p);
// The first problem an active effect finds with the input ("" if none).
std::string invalid_effects(const Parameters& p);

// A uniform deviate in [0, 1) from 53 bits of a 64-bit Mersenne twister, the same on every
// platform (std::uniform_real_distribution is not); effects that draw use it.
class EffectRandom {
public:
  explicit EffectRandom(std::uint64_t seed);
  double uniform();
  ~EffectRandom();
  EffectRandom(const EffectRandom&) = delete;
  EffectRandom& operator=(const EffectRandom&) = delete;

private:
  struct Engine;
  std::unique_ptr<Engine> engine_;
};

}  // namespace dem
