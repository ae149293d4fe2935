// Machine and platen compliance: a load frame is a spring in series with the specimen. The ram,
// whose displacement the laboratory reads as the specimen's shortening, pushes the top platen
// through a spring of stiffness k (N/m), or a loading column of length L and modulus E_col with the
// specimen's cross-section A (k = E_col A / L). The strain from the ram (the test's platen strain)
// then holds the spring's compression F / k, so the apparent modulus is the series combination
//     1 / E_apparent = 1 / E_specimen + A / (k H0),
// while the specimen's own stress-strain (the internal gauge) is unchanged.
//
// Mechanism: the top platen's surface sits F / k behind the ram (the wall's `point`), through the
// deformable-surface offsets of dem/wall.hpp. F is the platen force of the last step; the offset
// moves towards F / k by the relaxation k / (k + sum of the touching spheres' wall springs), which
// bounds the explicit platen-spring iteration's gain below 1 (stable for any k).
#include "dem/contact_law.hpp"
#include "dem/effects.hpp"

#include <algorithm>
#include <stdexcept>

namespace dem {

namespace {

class ComplianceHook : public ForceHook {
public:
  ComplianceHook(std::size_t wall, double stiffness, double spring_per_contact)
      : wall_(wall), k_(stiffness), k_contact_(spring_per_contact) {}

  void apply(Simulation& sim) override {
    Wall& w = sim.walls()[wall_];
    const std::size_t n = sim.particles().size();
    if (w.surface_offset.size() != n) {
      w.surface_offset.assign(n, Vec3::Zero());
      w.surface_rate.assign(n, Vec3::Zero());  // the surface moves along its normal only: no shear
    }
    // The offset is the state: the surface sits `behind` metres away from the specimen (along -n).
    const double behind = -w.surface_offset[0].dot(w.normal);
    const double load = -w.force_on_wall.dot(w.normal);  // compression positive
    const double relax = k_ / (k_ + k_contact_ * std::max(1, w.n_contacts));
    const double next = behind + relax * (std::max(0.0, load) / k_ - behind);
    std::fill(w.surface_offset.begin(), w.surface_offset.end(), Vec3(-next * w.normal));
  }

private:
  std::size_t wall_;
  double k_, k_contact_;
};

class MachineCompliance : public Effect {
public:
  std::string name() const override { return "machine_compliance"; }
  std::vector<EffectKey> keys() const override {
    return {{"stiffness_N_per_m", 0.0, 1e15, 0.0, 1.0, "series spring between the ram and the top platen (0: none)"},
            {"column_length_mm", 0.0, 1e5, 0.0, 1e-3, "or: a loading column of this length (0: none) ..."},
            {"column_E_GPa", 0.0, 1e4, 200.0, 1e9, "... and this modulus, with the specimen's cross-section"}};
  }
  std::string models() const override {
    return "the load frame's compliance: a spring in series between the displaced ram and the platen";
  }
  std::string signature() const override {
    return "ram-strain E = series combination 1 / (1 / E + A / (k H0)); gauge E unchanged";
  }
  std::string test() const override { return "tests/test_effects.cpp: Effects.MachineCompliance*"; }
  bool active(const EffectSettings& s) const override {
    return s["stiffness_N_per_m"] > 0.0 || s["column_length_mm"] > 0.0;
  }

  std::string invalid(const EffectSettings& s, const Parameters& p) const override {
    if (s["stiffness_N_per_m"] > 0.0 && s["column_length_mm"] > 0.0)
      return "effects.machine_compliance: give stiffness_N_per_m or column_length_mm (with column_E_GPa), not both";
    if (s["column_length_mm"] > 0.0 && !(s["column_E_GPa"] > 0.0))
      return "effects.machine_compliance.column_E_GPa must be > 0 with a loading column (valid (0, 10000])";
    if (p.platens.type == PlatenKind::fem)
      return "effects.machine_compliance with platens.type: fem is not supported (the FEM platen moves the same "
             "surface); use rigid platens: the spring can hold the platens' compliance too";
    return "";
  }

  static double stiffness(const EffectSettings& s, const Parameters& p) {
    const double area = pi * 0.25 * p.specimen.diameter * p.specimen.diameter;
    return s["stiffness_N_per_m"] > 0.0 ? s["stiffness_N_per_m"] : s["column_E_GPa"] * area / s["column_length_mm"];
  }

  void on_test_setup(const EffectSettings& s, const Parameters& p, Simulation& sim, const Platens& platens) const override {
    const std::string why = invalid(s, p);
    if (!why.empty()) throw std::invalid_argument(why);
    const double k = stiffness(s, p);
    const Particles& sp = sim.particles();
    const double r_max = *std::max_element(sp.radius.begin(), sp.radius.end());
    sim.add_hook(std::make_shared<ComplianceHook>(platens.top, k, wall_normal_stiffness(p.contact.E_c, r_max)));
  }
};

}  // namespace

std::unique_ptr<Effect> make_machine_compliance() { return std::make_unique<MachineCompliance>(); }

}  // namespace dem
