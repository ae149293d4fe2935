// The candidates of the measured-data loop's trace and add steps (issue 13): each effect of the
// catalogue (dem/effects.hpp) as one strength parameter the loop can fit, its range, and the
// probe value at which its signature is computed. The ranges are physical bounds of the mechanism
// (stated with each), never values a test plants: the loop must work on data it was not tuned on.
#pragma once

#include "dem/parameters.hpp"
#include "dem/particles.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace calibration {

struct EffectCandidate {
  std::string effect;     // the candidate's name: its catalogue effect's, or a variant's (crack_closure)
  std::string parameter;  // the loop's parameter, with its unit
  double lo, hi;          // its range (lo: the effect off)
  double probe;           // where the signature is computed
  bool log_scale;         // searched in ln(value) (a stiffness ratio spanning decades)
  std::string why_range;
  std::string variant_of;  // the catalogue effect a variant sets (empty: `effect` itself)
  const std::string& catalogue_effect() const { return variant_of.empty() ? effect : variant_of; }
  // The search's coordinate u of a value, and back: the value itself, or its log (log_scale).
  double to_u(double value) const { return log_scale ? std::log(value) : value; }
  double from_u(double u) const { return log_scale ? std::exp(u) : u; }
};

// The catalogue's effects as loop candidates, in catalogue order, and the variants: one effect
// searched along another of its keys' regimes (crack_closure: microcracks whose gaps close over the
// toe of granite's curve, where microcracks' own default gaps close within its first 1e-4 of strain).
const std::vector<EffectCandidate>& effect_candidates();
const EffectCandidate& effect_candidate(const std::string& effect);  // throws InputError if unknown

// The largest gap, over the bond length, of crack_closure's open bonds (effect_candidates.cpp says why).
extern const double crack_closure_max_gap_strain;

// The specimen's E that the compliance ratio is against: the elastic probe's (platen measure) with
// `p`'s E_c and K_s/K_n on `packing` (a pure function: `jobs` changes nothing but the time). It must
// be read past the specimen's seating toe (test.probe_strain; the quick preset sets it): in the toe
// it is a seating modulus, 14.7 against 82.8 GPa on the quick specimen.
double compliance_reference_E(const dem::Particles& packing, const dem::Parameters& p, int jobs);

// `base` with the candidate's effect at `value` (the other effects as in base). The machine
// compliance's ratio is k_specimen / k_machine with k_specimen = E A / H (E: `specimen_E`, Pa).
dem::Parameters with_effect(const dem::Parameters& base, const EffectCandidate& c, double value, double specimen_E);

}  // namespace calibration
