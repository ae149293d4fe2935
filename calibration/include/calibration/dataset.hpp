// A measured rock as calibration reads it: a dataset folder (data/<name>/dataset.yaml plus one CSV
// per test, see data/README.md) whose tests are triaxial compressions at given confinements.
#pragma once

#include "dem/parameters.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace calibration {

// A compression test's type by its confinement, the dataset format's rule: uniaxial at p = 0,
// triaxial above.
inline dem::TestKind compression_kind(double confining_pressure) {
  return confining_pressure > 0.0 ? dem::TestKind::triaxial : dem::TestKind::uniaxial;
}

struct MeasuredTest {
  double confining_pressure = 0.0;  // Pa
  dem::TestKind type = dem::TestKind::uniaxial;  // type: uniaxial (p = 0) or triaxial (p > 0)
  std::string file;                 // CSV beside dataset.yaml ("" for a point given by its peak alone)
  bool in_envelope = true;          // use: envelope (false: excluded, with the reason in the yaml)
  std::vector<double> axial_strain; // compression positive
  std::vector<double> sigma_1;      // Pa, axial stress (the deviator of the file plus p when it is one)
  // Optional columns (empty when the file has none): lateral_strain (expansion positive) and
  // volumetric_strain (compression positive), at the same rows as axial_strain.
  std::vector<double> lateral_strain, volumetric_strain;
  double peak_sigma_1 = 0.0;        // Pa, the largest of sigma_1
};

// How the curves' axial strain was measured (strain_measure): from the ram or platen displacement
// over the specimen's height (what a load frame's LVDT reads, machine compliance included) or by
// gauges on the specimen (unknown: not stated; read as platen).
enum class StrainMeasure { platen, gauge, unknown };

// What the dataset states about its own error (uncertainty: {stress_MPa, strain, lateral_strain}):
// one standard deviation of a point's ordinate, abscissa and lateral strain. NaN where not stated
// (a lateral strain then takes the axial strain's).
struct Uncertainty {
  double stress = NAN;  // Pa
  double strain = NAN;
  double lateral_strain = NAN;
};

// Single values the laboratory reports beside the curves (the dataset's `laboratory:` map); NaN where
// not given. E and nu are the elastic stage's target; a tensile strength starts the strength stage.
struct LaboratoryValues {
  double E = NAN;               // Pa (E_GPa)
  double nu = NAN;              // (nu)
  double direct_tension = NAN;  // Pa (direct_tension_MPa)
  double brazilian = NAN;       // Pa (brazilian_MPa): 2 P / (pi D t) at failure
};

struct Dataset {
  std::string name, rock;
  LaboratoryValues laboratory;
  std::string stress_measure;  // "deviator" or "sigma_1": what the files' ordinate is
  StrainMeasure strain_measure = StrainMeasure::unknown;
  Uncertainty uncertainty;
  double specimen_diameter = NAN, specimen_height = NAN;  // m (specimen: {diameter_mm, height_mm})
  std::vector<MeasuredTest> tests;
  // The tests of the envelope, by increasing confinement.
  std::vector<const MeasuredTest*> envelope() const;
};

// Reads DIR/dataset.yaml (or the yaml file itself) and its CSVs. Throws dem::InputError with one line
// naming the file and the problem: missing, malformed, an unknown key, a test without points, a
// negative pressure, a uniaxial test with a confinement, a non-finite value, a strain column of
// another length.
Dataset read_dataset(const std::string& path);

// Writes `d` as DIR/dataset.yaml plus one CSV per test with a curve (p<MPa>.csv; lateral_strain
// when the test has it), stress_measure sigma_1, `comment` as the yaml's opening comment and
// `extra_yaml` (whole lines of keys read_dataset accepts, e.g. `known:`) before the tests. What
// read_dataset reads back (to the printed precision, 10 digits).
void write_dataset(const std::string& dir, const Dataset& d, const std::string& source, const std::string& comment,
                   const std::string& extra_yaml = "");

}  // namespace calibration
