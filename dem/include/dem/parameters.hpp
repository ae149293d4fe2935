// Parameters of a rockdem run, in SI units.
//
// The defaults are the Lac du Bonnet calibration of Wang & Tonon (2009), Table 1 and Sections 2-4,
// so a run with no input file is meaningful. Input files use the same names with the unit in the key
// (E_c_GPa, tensile_MPa, ...); dem/input.hpp converts them into these SI fields.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <string>

namespace dem {

inline constexpr double pi = 3.14159265358979323846;
inline double deg_to_rad(double deg) { return deg * pi / 180.0; }

enum class PackingKind { random, fcc };
enum class TestKind { uniaxial, triaxial, tension, hydrostatic, brazilian };
enum class PlatenKind { rigid, fem };
// Axial loading (Section 3.2): displacement increments each held until the platens balance (the
// paper), or a constant platen velocity (faster; for comparison).
enum class LoadingMode { incremental, velocity };
// Confinement of triaxial and hydrostatic tests: the paper's membrane (Sec. 3.1, Eq. 6), or the
// conventional rigid cylindrical wall whose radius is servo-controlled to the confining pressure.
enum class LateralBoundaryKind { membrane, servo_wall };

// Where contacts that form after packing put their equilibrium distance (Section 2.1). The paper
// uses the interaction range, lambda (Ra + Rb); sum_of_radii makes late contacts start at touch.
enum class NewContactDistance { interaction_range, sum_of_radii };

struct SpecimenParameters {
  PackingKind packing = PackingKind::random;
  int particles = 2500;          // Section 4: 2500 spheres
  double diameter = 16e-3;       // m, Section 4
  double height = 32e-3;         // m
  double porosity = 0.42;        // packing porosity (Section 2.1): just jammed in this cylinder, mean R 0.70 mm
  std::uint64_t seed = 1;
  std::string file;              // a saved packing to load instead of generating one
  double radius_ratio = 1.6;     // r_max / r_min of the truncated Gaussian (Section 2.1)
  double density = 2650.0;       // kg/m^3, granite grain density
  double packing_friction = 0.1; // friction coefficient of the unbonded packing DEM ("relatively low")
  double equilibrium_force_ratio = 1e-3;  // packing ends when mean unbalanced / mean contact force is below
  double max_overlap_ratio = 0.02;        // ... and the largest overlap / smaller radius is below
  double fcc_radius = 0.0;       // m; 0 = chosen so the FCC cylinder holds about `particles` spheres
};

struct ContactParameters {
  double E_c = 104.7e9;              // Pa, particle Young's modulus (Section 4.1)
  double ks_kn = 0.085;              // K_s / K_n
  double interaction_range = 1.3;    // lambda (Section 2.1)
  double tensile_strength = 34.2e6;  // T, Pa (Section 4.2)
  double cohesion = 429e6;           // c, Pa
  double friction_angle = deg_to_rad(68.0);  // phi, rad
  double residual_friction_ratio = 0.3;      // phi_r / phi (Section 2.3)
  NewContactDistance new_contact_distance = NewContactDistance::interaction_range;
  double damping_normal = 0.0;       // normal dashpot, fraction of critical (Fig. 2)
  double damping_shear = 0.0;        // shear dashpot, fraction of critical
};

struct IntegrationParameters {
  double local_damping = 0.7;    // Cundall's non-viscous damping coefficient (0 = off)
  double timestep_safety = 0.5;  // time step = safety * critical time step estimate
  double density_scaling = 1.0;  // mass multiplier (>1 enlarges the time step; reported in outputs)
  double overlap_limit = 0.25;   // instability if |D_eq - d| / D_eq exceeds this for any contact
};

struct TestParameters {
  TestKind type = TestKind::uniaxial;
  double confining_pressure = 0.0;   // Pa
  double strain_rate = 2.5;          // 1/s, platen velocity / specimen height (quasi-static: see tests)
  double max_strain = 0.01;          // axial strain cap
  double stop_stress_fraction = 0.7; // stop once the stress falls below this fraction of the peak
  double stop_strain_span = 0.0;     // and has stayed below it over this axial strain (post_peak_stop.hpp; 2e-4 recommended)
  double probe_strain = 0.0;         // the elastic probe's platen strain, state B (A at half); 0: elastic_probe_parameters' rule
  LoadingMode loading = LoadingMode::velocity;
  double strain_increment = 2e-5;    // incremental loading: first axial strain increment
  double balance_tolerance = 0.01;   // |top - bottom| / mean platen stress that accepts an increment
  int max_hold_steps = 20000;        // an increment is accepted unbalanced after this many steps
  LateralBoundaryKind lateral_boundary = LateralBoundaryKind::membrane;
  int membrane_interval = 100;       // steps between re-identifications of the membrane spheres
  bool membrane_current_area = false; // Eq. 6 with the current (bulged) lateral area, not the initial
};

struct PlatenParameters {
  PlatenKind type = PlatenKind::rigid;
  double friction = 0.0;    // Coulomb coefficient of the platen-sphere contact (0 = frictionless)
  // Sphere-platen interface: sliding (frictionless or Coulomb, compression only), glued (spheres
  // within reach bonded in normal and shear, as tension tests always are: the DEM's "bonded
  // platens"), or bilateral (glued in the normal direction only, no shear: the DEM analogue of a
  // continuum's frictionless rigid platen, every end sphere held from the start).
  enum class Interface { sliding, glued, bilateral } interface = Interface::sliding;
  double E = 200e9;         // Pa, FEM platen (steel)
  double nu = 0.3;
  double diameter = 0.0;    // m, FEM platen (0: the specimen's diameter)
  double thickness = 10e-3; // m, FEM platen
  int element_degree = 1;   // FEM platen: Q1 or Q2
  int refinements = 2;      // FEM platen: global refinements of the coarse cylinder mesh
  int update_interval = 20; // steps between FEM platen surface updates (coupling/)
  std::string mesh_file;    // FEM platen: a coarse Gmsh mesh (meshes/) instead of the generated one
};

struct OutputParameters {
  int vtk_frames = 20;            // number of VTK snapshots over a test (0 = none)
  int history_interval = 100;     // steps between history rows
  std::int64_t checkpoint_interval = 20000;  // steps between checkpoints of `rockdem run` (0 = none)
};

// The effects of the catalogue (dem/effects.hpp), by "effect.key" (the input key without its
// "effects." section), in SI; a key that is absent takes its effect's default, which is off.
using EffectValues = std::map<std::string, double>;

struct Parameters {
  SpecimenParameters specimen;
  ContactParameters contact;
  IntegrationParameters integration;
  TestParameters test;
  PlatenParameters platens;
  OutputParameters output;
  EffectValues effects;
};

}  // namespace dem
