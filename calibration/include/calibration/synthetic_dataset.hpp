// A measured-looking dataset made by the model (make-dataset; the measured-data loop's blind tests,
// issue 13): the envelope's tests run with the parameters given (effects included), each loading
// curve resampled as a digitizer would and given noise of the size real digitized data has, plus
// optional distortions outside the effect catalogue. Nothing in the dataset names what made it.
#pragma once

#include "calibration/dataset.hpp"
#include "dem/parameters.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <vector>

namespace calibration {

struct SyntheticOptions {
  std::vector<double> pressures{0.0, 10e6, 20e6};  // Pa, the true confinements
  double noise_fraction = 0.01;   // sd of the noise on both axes, as a fraction of full scale
  std::uint64_t noise_seed = 1;
  int points = 60;                // digitized points per curve, evenly along the curve's length
  bool gauge = false;             // strain from the internal gauges (else the platens: the ram)
  double load_cell_offset = 0.0;  // Pa added to every stress (a load cell zeroed wrongly)
  double confining_label_factor = 1.0;  // the label is this x the true confinement
  bool lateral = false;           // also a lateral_strain column (the boundary spheres', as a gauge)
};

// `points` evenly spaced along a curve's length in the plane (strain / strain_scale, stress /
// stress_scale), as a hand digitizer spaces its clicks; the first and last rows kept. Each point
// as rows of the curve, (j, w): (1 - w) x row j - 1 + w x row j, so any column of the curve (the
// lateral strain too) is read at the same points.
std::vector<std::pair<std::size_t, double>> digitized_rows(const std::vector<double>& strain, const std::vector<double>& stress,
                                                           int points, double strain_scale, double stress_scale);

// Runs the tests (`jobs` at once) and writes nothing: the dataset (stress_measure sigma_1, its
// uncertainty the noise's sd, laboratory E and nu from the unconfined test's gauges when p = 0 is
// among the pressures).
Dataset synthetic_dataset(const std::string& name, const dem::Parameters& p, const dem::Particles& packing,
                          const SyntheticOptions& o, int jobs);

}  // namespace calibration
