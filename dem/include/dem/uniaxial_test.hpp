// Unconfined compression between rigid platens at constant platen velocity (a first laboratory test;
// the paper's incremental-displacement procedure of Section 3.2 and the membrane come with the
// triaxial protocol). The bottom platen is fixed, the top one moves down at strain_rate * H0. Axial
// stress is the platen force over the initial cross-section; axial strain the platen approach over
// H0; lateral strain from the lateral boundary spheres. The test stops at test.max_strain, or once
// the stress has fallen below test.stop_stress_fraction of the peak.
#pragma once

#include "dem/measurement.hpp"
#include "dem/parameters.hpp"
#include "dem/simulation.hpp"

#include <memory>
#include <string>
#include <vector>

namespace dem {

struct HistoryRow {
  std::int64_t step;
  double time;             // s
  double axial_strain;     // compression positive
  double stress_top;       // Pa, compression positive
  double stress_bottom;    // Pa
  double lateral_strain;   // expansion positive
  double volumetric_strain;  // compression positive
  std::int64_t n_tensile, n_shear, n_residual;
  double kinetic_energy;   // J
  double unbalanced_force_ratio;
};

struct TestResult {
  std::vector<HistoryRow> history;
  MacroProperties macro;
  double crack_initiation_stress = 0.0;  // Pa, stress when failures first exceed 0.5% of the bonds
  std::int64_t steps = 0;
  double wall_s = 0.0;
  double time_step = 0.0;                // s
  double height0 = 0.0;                  // m
  double area0 = 0.0;                    // m^2
  std::size_t n_particles = 0, n_bonds_initial = 0, n_bonds_final = 0;
  std::string stop_reason;
};

// Called by the protocol while it runs (output and progress live outside the engine).
struct TestObserver {
  virtual ~TestObserver() = default;
  virtual void on_start(const Simulation&, const TestResult&) {}
  virtual void on_sample(const Simulation&, const HistoryRow&, double progress_fraction) {}
  virtual void on_frame(const Simulation&, double /*axial_strain*/) {}
  virtual void on_finish(const Simulation&, const TestResult&) {}
};

// Bonds the packing (Section 2.1) and returns the engine ready for a test.
std::unique_ptr<Simulation> make_bonded_simulation(Particles s, const Parameters& p);

TestResult run_uniaxial_compression(Simulation& sim, const Parameters& p, TestObserver* observer = nullptr);

}  // namespace dem
