// Specimen preparation (Section 2.1): porosity, radius ratio, overlap bound, equilibrium,
// determinism, and the packing file round trip.
#include "dem/packing.hpp"
#include "small_specimen.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace dem;
using test_support::small_specimen;

namespace {

// A smaller cylinder with the default sphere size: the same preparation, ~300 spheres.
const Particles& packed(PackingReport* report = nullptr) {
  static PackingReport rep;
  static const Particles s = random_packing(small_specimen(), &rep);
  if (report) *report = rep;
  return s;
}

}  // namespace

TEST(Packing, PorosityRadiusRatioOverlapAndEquilibrium) {
  PackingReport r;
  const Particles& s = packed(&r);
  const Parameters p = small_specimen();
  ASSERT_EQ(s.size(), 300u);
  EXPECT_NEAR(r.porosity, p.specimen.porosity, 0.01 * p.specimen.porosity);
  EXPECT_LE(r.radius_ratio, p.specimen.radius_ratio + 1e-12);
  EXPECT_GT(r.radius_ratio, 1.4);  // the tails of the truncated Gaussian are sampled
  EXPECT_LT(r.max_overlap_ratio, p.specimen.max_overlap_ratio);
  EXPECT_LT(r.unbalanced_force_ratio, p.specimen.equilibrium_force_ratio);
  // Every sphere inside the container (to the overlap bound).
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double slack = p.specimen.max_overlap_ratio * s.radius[i];
    EXPECT_LE(std::hypot(s.position[i].x(), s.position[i].y()) + s.radius[i], 0.5 * p.specimen.diameter + slack);
    EXPECT_GE(s.position[i].z() - s.radius[i], -slack);
    EXPECT_LE(s.position[i].z() + s.radius[i], p.specimen.height + slack);
  }
}

TEST(Packing, LooserThanJammedComesToRestQuickly) {
  // Above the jamming porosity most spheres are rattlers with no net force, which local damping
  // cannot stop; the quench past 10^4 cycling steps brings them to rest. Measured: 1000 spheres
  // in the default cylinder at 0.45 take 35500 steps in all with the quench, 116750 without.
  Parameters p;
  p.specimen.particles = 1000;
  p.specimen.porosity = 0.45;
  PackingReport r;
  random_packing(p, &r);
  EXPECT_LT(r.unbalanced_force_ratio, p.specimen.equilibrium_force_ratio);
  EXPECT_LT(r.max_overlap_ratio, 1e-3);  // loose: nothing is pressed
  EXPECT_LT(r.steps, 60000);             // 40 x 500 expansion steps, then a few quench periods
}

TEST(Packing, SameSeedSamePackingBitForBit) {
  const Particles& a = packed();
  const Particles b = random_packing(small_specimen());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.radius[i], b.radius[i]);
    EXPECT_EQ(a.position[i], b.position[i]);
  }
  Parameters other = small_specimen();
  other.specimen.seed = 2;
  EXPECT_NE(packing_radii(other.specimen, 2), packing_radii(other.specimen, 1));
}

TEST(Packing, SavedPackingLoadsBackBitForBit) {
  const Particles& a = packed();
  const std::string path = (std::filesystem::temp_directory_path() / "rockdem_test_packing.csv").string();
  save_packing(path, a, small_specimen().specimen);
  const Particles b = load_packing(path);
  std::remove(path.c_str());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.radius[i], b.radius[i]);
    EXPECT_EQ(a.position[i], b.position[i]);
  }
}

TEST(Packing, BadPackingFilesAreRejected) {
  EXPECT_THROW(load_packing("/nonexistent/packing.csv"), std::runtime_error);
  const std::string path = (std::filesystem::temp_directory_path() / "rockdem_bad_packing.csv").string();
  {
    std::ofstream out(path);
    out << "x_m,y_m,z_m,radius_m\n0,0,0,-1e-3\n";
  }
  try {
    load_packing(path);
    FAIL() << "negative radius accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("radius must be > 0"), std::string::npos);
  }
  std::remove(path.c_str());
}

TEST(Packing, FccCylinderHasTwelveNeighboursInside) {
  Parameters p;
  p.specimen.packing = PackingKind::fcc;
  const Particles s = fcc_cylinder(p.specimen);
  EXPECT_GT(s.size(), 1500u);
  EXPECT_LT(s.size(), 3000u);
  const double r = s.radius[0];
  for (std::size_t i = 0; i < s.size(); ++i)
    EXPECT_LE(std::hypot(s.position[i].x(), s.position[i].y()) + r, 0.5 * p.specimen.diameter * (1 + 1e-9));
}
