#include "calibration/effect_candidates.hpp"

#include "calibration/deformability.hpp"
#include "dem/effects.hpp"
#include "dem/input.hpp"

#include <cmath>
#include <stdexcept>

namespace calibration {

const std::vector<EffectCandidate>& effect_candidates() {
  static const std::vector<EffectCandidate> all = {
      {"bond_strength", "lognormal_cv", 0.0, 1.0, 0.3, false,
       "coefficient of variation of the bonds' strengths; above 1 most bonds are far weaker than the mean", ""},
      {"microcracks", "fraction", 0.0, 0.6, 0.2, false,
       "fraction of bonds open at the start (gaps up to the effect's default 1e-4 of the bond length); "
       "above 0.6 the specimen is no longer a bonded rock", ""},
      {"crack_closure", "fraction", 0.0, 0.6, 0.2, false,
       "fraction of bonds open at the start with gaps up to 1e-3 of the bond length, closing over the first "
       "~1e-3 of axial strain (granite's crack-closure toe, to about a fifth of its peak); above 0.6 the "
       "specimen is no longer a bonded rock",
       "microcracks"},
      {"machine_compliance", "compliance_ratio", 0.01, 3.0, 0.3, true,
       "k_specimen / k_machine: from a stiff frame (1%) to one three times softer than the specimen", ""},
      {"end_non_flatness", "relief_per_height", 0.0, 2e-3, 5e-4, false,
       "peak-to-valley relief of each end over the specimen height; ISRM asks for 0.02 mm on 50 mm (4e-4)", ""},
      {"end_friction", "platen_friction", 0.0, 0.6, 0.3, false, "Coulomb coefficient of steel on rock, 0 to 0.6", ""},
      {"bond_moments", "moment_stiffness_factor", 0.0, 2.0, 1.0, false,
       "beta_b = beta_t: 1 is a beam of the bond's section, 2 twice as stiff", ""},
      {"rolling_resistance", "rolling_friction", 0.0, 0.6, 0.2, false,
       "mu_r of broken contacts: 0 rolls freely, ~0.1-0.5 the range that models grain shape in bonded-particle "
       "models of rock and sand; beyond 0.6 a contact resists rolling more than most grains slide", ""},
  };
  return all;
}

const EffectCandidate& effect_candidate(const std::string& effect) {
  for (const EffectCandidate& c : effect_candidates())
    if (c.effect == effect) return c;
  std::string list;
  for (const EffectCandidate& c : effect_candidates()) list += (list.empty() ? "" : ", ") + c.effect;
  throw dem::InputError("unknown effect '" + effect + "' (valid: " + list + ")");
}

// Granite cored from depth carries stress-relief cracks that close in the first part of an
// unconfined test (Walsh 1965; Martin & Chandler 1994 for Lac du Bonnet), up to a stress of the
// order of a fifth of its strength: ~40 MPa at a modulus of 60-70 GPa, an axial strain of ~6e-4.
// A gap e D_0 closes when its bond has shortened by e, so gaps drawn on [0, 1e-3] close over such
// a toe, whatever the specimen's strength; the microcracks effect's default, 1e-4, closes within
// the first ~8 MPa. The figure is the literature's order, the same on every dataset; it was chosen
// after the measured LdB curves' toe had been seen (README), so those curves are no blind test of it.
const double crack_closure_max_gap_strain = 1e-3;

namespace {
// An effect's key in SI, checked against what the catalogue declares (a renamed key must not be
// set silently where no effect reads it).
void set_key(dem::Parameters& p, const std::string& effect, const std::string& key, double si) {
  for (const auto& e : dem::effect_catalogue()) {
    if (e->name() != effect) continue;
    for (const dem::EffectKey& k : e->keys())
      if (k.name == key) {
        p.effects[effect + "." + key] = si;
        return;
      }
  }
  throw std::logic_error("effect_candidates: the catalogue has no key effects." + effect + "." + key);
}
}  // namespace

double compliance_reference_E(const dem::Particles& packing, const dem::Parameters& p, int jobs) {
  return elastic_sweep(packing, p, {{p.contact.E_c, p.contact.ks_kn}}, jobs).front().E;
}

dem::Parameters with_effect(const dem::Parameters& base, const EffectCandidate& c, double v, double specimen_E) {
  dem::Parameters p = base;
  const std::string& e = c.effect;
  if (e == "bond_strength") {
    set_key(p, e, "lognormal_cv", v);
  } else if (e == "microcracks") {
    set_key(p, e, "fraction", v);
  } else if (e == "crack_closure") {
    set_key(p, c.catalogue_effect(), "fraction", v);
    set_key(p, c.catalogue_effect(), "max_gap_strain", crack_closure_max_gap_strain);
  } else if (e == "machine_compliance") {
    const double area = M_PI * 0.25 * p.specimen.diameter * p.specimen.diameter;
    set_key(p, e, "stiffness_N_per_m", specimen_E * area / (p.specimen.height * v));
  } else if (e == "end_non_flatness") {
    set_key(p, e, "random_um", v * p.specimen.height);  // SI: metres
  } else if (e == "end_friction") {
    p.platens.friction = v;
  } else if (e == "rolling_resistance") {
    set_key(p, e, "rolling_friction", v);
  } else if (e == "bond_moments") {
    set_key(p, e, "bending_stiffness_factor", v);
    set_key(p, e, "twisting_stiffness_factor", v);
  } else {
    throw dem::InputError("with_effect: no loop parameter for effect '" + e + "'");
  }
  const std::string why = dem::invalid_effects(p);
  if (!why.empty()) throw dem::InputError("effect " + e + " at " + std::to_string(v) + ": " + why);
  return p;
}

}  // namespace calibration
