// Random numbers that are the same on every platform and standard library: std::mt19937_64 is
// fully specified, but std::normal_distribution and std::uniform_real_distribution are not.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace dem {

class Random {
public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform on [0, 1) from the top 53 bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Standard normal by Box-Muller (one value per call, the pair's second discarded for simplicity).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

private:
  std::mt19937_64 engine_;
};

}  // namespace dem
