// Laboratory tests on the bonded specimen (Sections 3.2, 4.4), run as the stages their row of
// dem/test_protocol.hpp names:
//   uniaxial:    bottom platen fixed, top platen driven down at strain_rate * H0.
//   triaxial:    confinement first: the membrane (Eq. 6, dem/membrane.hpp) and both platens
//                (servo-controlled to the same stress) bring the all-round pressure up to p and hold
//                it to equilibrium; then axial loading as in the uniaxial test at constant p.
//   hydrostatic: the confinement stage alone, recording volumetric strain against pressure.
//   tension:     spheres within the interaction range of the platens are glued to them
//                (unbreakable, Section 4.4); the top platen is pulled up at strain_rate * H0.
//   brazilian:   the specimen cylinder (diameter D, height t) turned into a disc with its axis along
//                y (make_bonded_simulation), compressed across its diameter between the platens at
//                strain_rate * D; the stress columns are 2 P / (pi D t) (the indirect tensile stress
//                at the disc's centre) and its peak is the Brazilian tensile strength. No membrane.
// The platens (dem/platens.hpp) are rigid or deformable; the lateral surface (dem/lateral_boundary.hpp)
// is confined by the membrane (test.lateral_boundary: membrane) or by a rigid, frictionless
// cylindrical wall servo-controlled to the pressure (servo_wall), or left free. The axial stage
// loads at constant platen velocity or by held increments (dem/axial_loading.hpp).
// Axial stress: platen force over the initial cross-section (compression positive); axial strain
// two ways: platen approach over the height at the start of axial loading, and an internal gauge
// over the central half of the height (dem/measurement.hpp: AxialGauge, what a laboratory's LVDTs
// between rings on the specimen read); lateral strain: radial displacements of the lateral boundary
// spheres over their own radial positions, of all of them and of those between the gauge planes
// (a mid-height circumferential gauge). Axial loading stops at test.max_strain, or once the
// stress has fallen below test.stop_stress_fraction of its peak after the specimen is damaged
// (and, in compression, stayed there over test.stop_strain_span: dem/post_peak_stop.hpp). The
// average stress tensor of the assembly (Love-Weber, from the contact forces) is sampled beside
// the platen stress.
#pragma once

#include "dem/axial_loading.hpp"
#include "dem/lateral_boundary.hpp"
#include "dem/measurement.hpp"
#include "dem/parameters.hpp"
#include "dem/platens.hpp"
#include "dem/simulation.hpp"
#include "dem/test_protocol.hpp"

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace dem {

struct HistoryRow {
  int stage;               // 0 confinement, 1 axial loading
  std::int64_t step;
  double time;             // s
  double confining_pressure;  // Pa (membrane)
  double axial_strain;     // compression positive (tension tests: extension negative)
  double stress_top;       // Pa, compression positive
  double stress_bottom;    // Pa
  double lateral_strain;   // expansion positive, all boundary spheres
  double volumetric_strain;  // compression positive, platen axial and all boundary spheres
  double gauge_axial_strain;    // internal axial gauge (central half of the height), compression positive
  double gauge_lateral_strain;  // boundary spheres between the gauge planes, expansion positive
  double love_axial_stress;  // Pa, compression positive, average stress tensor zz
  double love_lateral_stress;  // Pa, mean of xx and yy
  std::int64_t n_tensile, n_shear, n_residual;
  double kinetic_energy;   // J
  double unbalanced_force_ratio;
};

// What the confinement stage adds (triaxial, hydrostatic).
struct ConfinementResult {
  std::int64_t steps = 0;
  double bulk_modulus = 0.0;  // Pa, p / volumetric strain at the end of the stage
};

// What the axial loading stage adds.
struct AxialLoadingResult {
  MacroProperties macro;                 // moduli and peak of the loading curve
  double peak_deviator = 0.0;            // Pa, compression: peak (sigma_1 - p)
  double tensile_strength = 0.0;         // Pa, tension: peak tensile platen stress; Brazilian: 2 P_max / (pi D t)
  double love_platen_difference = 0.0;   // (Love-Weber zz - platen) / platen at the peak
  std::int64_t increments = 0;           // incremental loading: accepted increments
  std::int64_t unbalanced_increments = 0;  // ... of which accepted after test.max_hold_steps
};

struct TestResult {
  // What every test measures.
  std::vector<HistoryRow> history;
  double confining_pressure = 0.0;       // Pa
  double crack_initiation_stress = 0.0;  // Pa, stress when failures first exceed 0.5% of the bonds
  std::int64_t steps = 0;
  double wall_s = 0.0;
  double time_step = 0.0;                // s
  double height0 = 0.0;                  // m, platen gap at the start of the last stage
  double gauge_length = 0.0;             // m, reference length of the internal axial gauge
  double area0 = 0.0;                    // m^2, platen force per stress (pi R^2; Brazilian pi D t / 2)
  std::size_t n_particles = 0, n_bonds_initial = 0, n_bonds_final = 0;
  std::string stop_reason;
  // What its stages and its lateral boundary add.
  ConfinementResult confinement;
  AxialLoadingResult axial;
  LateralBoundaryReport lateral;         // the membrane's bookkeeping (zero for the others)
};

class LaboratoryTest;

// Called by the protocol while it runs (output and progress live outside the engine).
struct TestObserver {
  virtual ~TestObserver() = default;
  virtual void on_start(const Simulation&, const TestResult&) {}
  virtual void on_sample(const Simulation&, const HistoryRow&, double /*progress_fraction*/) {}
  virtual void on_frame(const Simulation&, double /*axial_strain*/) {}
  // After every history sample that does not end the test: a consistent state to checkpoint.
  virtual void on_safe_point(const LaboratoryTest&) {}
  virtual void on_finish(const Simulation&, const TestResult&) {}
};

// One laboratory test on one simulation, resumable: run() goes from wherever the test is to its end,
// and save_state / load_state carry the simulation, the lateral boundary and the protocol's own
// progress through a checkpoint, so a resumed test finishes bit for bit as an uninterrupted one.
class LaboratoryTest {
public:
  // Adds the platens and the lateral boundary (membrane, servo wall or free surface) to a bonded
  // simulation; `deformable` makes the platens of platens.type: fem.
  LaboratoryTest(Simulation& sim, const Parameters& p, const DeformablePlatenFactory& deformable = {});
  ~LaboratoryTest();
  TestResult run(TestObserver* observer = nullptr);
  void save_state(StateWriter& w) const;
  void load_state(StateReader& r);  // on a test constructed from the same input and packing
  const Simulation& simulation() const { return sim_; }

  // Where the protocol is (what a checkpoint needs beyond the simulation).
  struct Progress {
    int stage = 0;                 // 0 confinement, 1 axial loading, 2 done
    std::int64_t k = 0;            // steps done in the confinement stage
    int balanced_checks = 0;
    std::int64_t step0 = 0;
    double h0 = 0.0;               // m, height at the start of the stage
    double next_frame = 0.0, peak = 0.0, strain_at_peak = 0.0, love_at_peak = 0.0;
    double below_stop_fraction_since = -1.0;  // dem/post_peak_stop.hpp
    std::int64_t bonds0 = 0, failures0 = 0;
    std::vector<StressStrainPoint> curve;
  };

private:
  void confine(TestObserver* observer);
  void begin_axial();
  void load_axially(TestObserver* observer);
  void finish();
  HistoryRow sample(int stage, double pressure) const;

  Simulation& sim_;
  Parameters p_;
  const TestProtocol& protocol_;  // which stages run (dem/test_protocol.hpp)
  double target_pressure_ = 0.0;  // Pa, the confining pressure this test holds (0: unconfined)
  double radius_ = 0.0, area0_ = 0.0;  // area0_: the platen force per stress (pi R^2; Brazilian pi D t / 2)
  Platens platens_;
  std::unique_ptr<LateralBoundary> lateral_;
  std::unique_ptr<AxialLoading> loading_;  // velocity or increments (dem/axial_loading.hpp)
  AxialGauge gauge_;  // from the reference positions at the start of axial loading
  TestResult result_;
  Progress progress_;
  double wall_s_before_ = 0.0;  // wall time of the run before a resume
  std::chrono::steady_clock::time_point run_start_ = std::chrono::steady_clock::now();
  bool resumed_ = false;
};

// Runs the test that p.test.type names from the start.
TestResult run_laboratory_test(Simulation& sim, const Parameters& p, TestObserver* observer = nullptr,
                               const DeformablePlatenFactory& deformable = {});

}  // namespace dem
