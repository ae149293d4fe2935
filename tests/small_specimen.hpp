// The small bonded specimen the integration tests share: 300 spheres in an 8 x 16 mm cylinder.
// The walls of a smaller cylinder loosen the packing: at 0.44 it is just jammed (max overlap ~6%).
#pragma once

#include "dem/packing.hpp"
#include "dem/parameters.hpp"

namespace test_support {

inline dem::Parameters small_specimen() {
  dem::Parameters p;
  p.specimen.particles = 300;
  p.specimen.diameter = 8e-3;
  p.specimen.height = 16e-3;
  p.specimen.porosity = 0.44;
  p.specimen.max_overlap_ratio = 0.08;
  p.output.history_interval = 20;
  return p;
}

// Packed once per test program (only the specimen parameters above shape it).
inline const dem::Particles& small_packing() {
  static const dem::Particles s = dem::random_packing(small_specimen());
  return s;
}

}  // namespace test_support
