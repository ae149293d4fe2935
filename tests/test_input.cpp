// Input keys: defaults, units, overrides, and one-line errors for bad values.
#include "dem/input.hpp"
#include "dem/test_protocol.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace dem;

namespace {
std::string error_of(const std::vector<std::string>& overrides, const std::string& file = "") {
  try {
    read_parameters(file, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
std::string write(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST(Input, DefaultsAreThePapersLacDuBonnetCalibration) {
  const Parameters p = read_parameters("");
  EXPECT_DOUBLE_EQ(p.contact.E_c, 104.7e9);
  EXPECT_DOUBLE_EQ(p.contact.ks_kn, 0.085);
  EXPECT_DOUBLE_EQ(p.contact.cohesion, 429e6);
  EXPECT_DOUBLE_EQ(p.contact.tensile_strength, 34.2e6);
  EXPECT_NEAR(p.contact.friction_angle, 68.0 * pi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.contact.interaction_range, 1.3);
  EXPECT_EQ(p.specimen.particles, 2500);
  EXPECT_DOUBLE_EQ(p.specimen.diameter, 16e-3);
}

TEST(Input, YamlJsonAndOverridesConvertToSI) {
  const std::string y = write("rockdem_in.yaml", "contact:\n  E_c_GPa: 50\nspecimen:\n  diameter_mm: 20\n");
  const std::string j = write("rockdem_in.json", R"({"contact": {"E_c_GPa": 50}, "specimen": {"diameter_mm": 20}})");
  for (const std::string& f : {y, j}) {
    const Parameters p = read_parameters(f, {"contact.friction_deg=30", "test.strain_rate_per_s=2"});
    EXPECT_DOUBLE_EQ(p.contact.E_c, 50e9);
    EXPECT_DOUBLE_EQ(p.specimen.diameter, 20e-3);
    EXPECT_NEAR(p.contact.friction_angle, 30.0 * pi / 180.0, 1e-15);
    EXPECT_DOUBLE_EQ(p.test.strain_rate, 2.0);
  }
}

struct BadCase {
  std::string override_;
  std::string must_mention;
};

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, GivesAOneLineErrorNamingKeyAndRange) {
  const std::string e = error_of({GetParam().override_});
  ASSERT_FALSE(e.empty()) << "accepted " << GetParam().override_;
  EXPECT_NE(e.find(GetParam().must_mention), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadInput,
    ::testing::Values(BadCase{"contact.E_c_GPa=-5", "valid (0, 10000]"}, BadCase{"contact.E_c_GPa=nan", "finite"},
                      BadCase{"contact.E_c_GPa=abc", "expected a finite number"},
                      BadCase{"specimen.porosity=0.1", "valid [0.3, 0.7]"},
                      BadCase{"specimen.porosity=0.95", "specimen.porosity"},
                      BadCase{"specimen.particles=2.5", "integer"}, BadCase{"specimen.particles=-3", "specimen.particles"},
                      BadCase{"contact.ks_kn=-0.1", "contact.ks_kn"},
                      BadCase{"contact.friction_deg=95", "valid [0, 89.9]"},
                      BadCase{"contact.interaction_range=0.5", "contact.interaction_range"},
                      BadCase{"contact.tensile_MPa=-1", "contact.tensile_MPa"},
                      BadCase{"contact.fricton_deg=30", "unknown input key 'contact.fricton_deg'"},
                      BadCase{"contacts.E_c_GPa=30", "unknown input section 'contacts'"},
                      BadCase{"specimen.packing=hexagonal", "random | fcc"},
                      BadCase{"test.type=shear_box", "uniaxial | triaxial | tension | hydrostatic | brazilian"},
                      BadCase{"platens.type=steel", "rigid | fem"},
                      BadCase{"platens.diameter_mm=10", "at least as wide as the specimen"},
                      BadCase{"platens.element_degree=3", "platens.element_degree"},
                      BadCase{"test.lateral_boundary=wall", "membrane | servo_wall"},
                      BadCase{"output.checkpoint_interval_steps=-5", "output.checkpoint_interval_steps"},
                      BadCase{"integration.timestep_safety=0", "integration.timestep_safety"},
                      BadCase{"integration.timestep_safety=2", "integration.timestep_safety"},
                      BadCase{"noequals", "expected section.key=value"}));

TEST(Input, BadFilesAreReported) {
  EXPECT_NE(error_of({}, "/nonexistent/in.yaml").find("cannot be opened"), std::string::npos);
  const std::string f = write("rockdem_bad.yaml", "contact: [1, 2\n");
  EXPECT_NE(error_of({}, f).find("not valid YAML"), std::string::npos);
  const std::string g = write("rockdem_bad2.yaml", "contact:\n  E_c_GPa: 100\n  bogus_key: 1\n");
  EXPECT_NE(error_of({}, g).find("unknown input key 'contact.bogus_key'"), std::string::npos);
}

// test.type takes its names from the protocol table (dem/test_protocol.hpp): every row is a valid
// input, names and kinds map one to one, and the stages of each test are the ones its README row
// describes.
TEST(Input, TestTypesAreTheProtocolTable) {
  std::vector<std::string> names;
  for (const dem::TestProtocol& t : dem::test_protocols()) {
    const dem::Parameters p = dem::read_parameters("", {std::string("test.type=") + t.name});
    EXPECT_EQ(p.test.type, t.kind) << t.name;
    EXPECT_EQ(&dem::test_protocol(t.kind), &t);
    EXPECT_TRUE(t.confinement || t.axial_loading) << t.name;
    names.push_back(t.name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"uniaxial", "triaxial", "tension", "hydrostatic", "brazilian"}));
  using dem::TestKind;
  EXPECT_TRUE(dem::test_protocol(TestKind::triaxial).confinement && dem::test_protocol(TestKind::triaxial).axial_loading);
  EXPECT_FALSE(dem::test_protocol(TestKind::hydrostatic).axial_loading);
  EXPECT_EQ(dem::test_protocol(TestKind::tension).axial_direction, -1.0);
  EXPECT_TRUE(dem::test_protocol(TestKind::tension).glued_platens);
  EXPECT_EQ(dem::test_protocol(TestKind::brazilian).setup, dem::SpecimenSetup::brazilian_disc);
  EXPECT_THROW(dem::read_parameters("", {"test.type=shear_box"}), dem::InputError);
}

// Every named parameter set a user can pick (examples/*.yaml) reads as an input; the LdB sets
// carry what their names say (the calibrated set: lambda 1.5, c 170 MPa; see its header).
TEST(Input, ExampleParameterSetsRead) {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(ROCKDEM_SOURCE_DIR "/examples")) {
    if (f.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(dem::read_parameters(f.path().string())) << f.path();
    ++n;
  }
  EXPECT_GE(n, 3);
  const dem::Parameters ldb = dem::read_parameters(ROCKDEM_SOURCE_DIR "/examples/ldb_calibrated.yaml");
  EXPECT_EQ(ldb.contact.interaction_range, 1.5);
  EXPECT_NEAR(ldb.contact.cohesion, 170e6, 1.0);
  const dem::Parameters c416 = dem::read_parameters(ROCKDEM_SOURCE_DIR "/examples/ldb_calibrated_lambda1.5_c416.yaml");
  EXPECT_NEAR(c416.contact.cohesion, 416e6, 1.0);
  EXPECT_EQ(c416.contact.tensile_strength, ldb.contact.tensile_strength);
}
