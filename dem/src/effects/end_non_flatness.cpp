// End non-flatness (platen seating): a laboratory specimen's end faces are ground flat only to some
// tolerance (ISRM: 0.02 mm), so a platen first touches the high points and takes load
// progressively as they flatten. Here each platen's contact surface gets a relief: under sphere i
// it lies d_i behind the plane (dem/wall.hpp: Wall::relief), with
//     d_i = tilt (1 + x_i / R) / 2  +  random f(x_i, y_i),
// a tilt of the face across the diameter and a smooth random relief f in [0, 1] (six cosine modes
// with wavelengths between four mean sphere diameters and the specimen diameter, random
// directions and phases, rescaled to [0, 1]); the two ends draw their own. The relief is fixed to
// the spheres at the start of the test (their lateral motion is small against its wavelengths). The
// platen strain then shows a seating toe about as long as the relief over the height, which the
// internal gauge between planes inside the specimen does not see.
#include "dem/effects.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace dem {

namespace {

class EndNonFlatness : public Effect {
public:
  std::string name() const override { return "end_non_flatness"; }
  std::vector<EffectKey> keys() const override {
    return {{"tilt_um", 0.0, 1e4, 0.0, 1e-6, "height difference of each end face across its diameter (0: none)"},
            {"random_um", 0.0, 1e4, 0.0, 1e-6, "peak-to-valley of a smooth random relief of each end face (0: none)"},
            {"seed", 0.0, 2147483647.0, 1.0, 1.0, "random seed of the relief", true}};
  }
  std::string models() const override {
    return "end faces not flat (a tilt and a random relief): the platens take load progressively (seating)";
  }
  std::string signature() const override {
    return "a seating toe in the platen strain (axial-strain intercept growing with the amplitude), absent in the gauge strain";
  }
  std::string test() const override { return "tests/test_effects.cpp: Effects.EndNonFlatness*"; }
  bool active(const EffectSettings& s) const override { return s["tilt_um"] > 0.0 || s["random_um"] > 0.0; }
  std::string invalid(const EffectSettings&, const Parameters& p) const override {
    if (p.platens.type == PlatenKind::fem)
      return "effects.end_non_flatness with platens.type: fem is not supported (use rigid platens)";
    return "";
  }

  void on_test_setup(const EffectSettings& s, const Parameters& p, Simulation& sim, const Platens& platens) const override {
    const Particles& sp = sim.particles();
    const double radius = 0.5 * p.specimen.diameter, tilt = s["tilt_um"], amplitude = s["random_um"];
    double r_mean = 0.0;
    for (const double r : sp.radius) r_mean += r / static_cast<double>(sp.size());
    EffectRandom random(static_cast<std::uint64_t>(s["seed"]));
    for (const std::size_t w : {platens.bottom, platens.top}) {
      // Six modes: wavelength log-uniform on [4 mean diameters, the diameter].
      std::array<double, 6> kx{}, ky{}, phase{};
      const double l_min = std::min(8.0 * r_mean, 2.0 * radius), l_max = 2.0 * radius;
      for (std::size_t m = 0; m < kx.size(); ++m) {
        const double wavelength = l_min * std::pow(l_max / l_min, random.uniform());
        const double angle = 2.0 * pi * random.uniform();
        kx[m] = 2.0 * pi / wavelength * std::cos(angle);
        ky[m] = 2.0 * pi / wavelength * std::sin(angle);
        phase[m] = 2.0 * pi * random.uniform();
      }
      std::vector<double> field(sp.size(), 0.0);
      for (std::size_t i = 0; i < sp.size(); ++i)
        for (std::size_t m = 0; m < kx.size(); ++m)
          field[i] += std::cos(kx[m] * sp.position[i].x() + ky[m] * sp.position[i].y() + phase[m]);
      const auto [lo, hi] = std::minmax_element(field.begin(), field.end());
      const double span = *hi - *lo > 0.0 ? *hi - *lo : 1.0;
      std::vector<double>& relief = sim.walls()[w].relief;
      relief.assign(sp.size(), 0.0);
      for (std::size_t i = 0; i < sp.size(); ++i)
        relief[i] = tilt * 0.5 * (1.0 + sp.position[i].x() / radius) + amplitude * (field[i] - *lo) / span;
    }
  }
};

}  // namespace

std::unique_ptr<Effect> make_end_non_flatness() { return std::make_unique<EndNonFlatness>(); }

}  // namespace dem
