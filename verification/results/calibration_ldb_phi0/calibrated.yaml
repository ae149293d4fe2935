# Calibrated by `calibrate` against ldb_granite_martin1997: Eq. 9 0.3665 at evaluation 6 of 10 (NOT within the tolerance 0.05).
# On the packing 2500 spheres, fnv1a 953315ea2e3f3f44 (/tmp/ldb_phi0/run/packing.csv): a packing is part of its calibration (Sec. 4.3); other seeds give the packing scatter.
# Use: rockdem run THIS_FILE [--set specimen.file=PACKING] [--set test.type=...]
specimen:
  density_kg_m3: 2650.0
  diameter_mm: 16.0
  equilibrium_force_ratio: 0.001
  fcc_radius_mm: 0.0
  file: ""
  height_mm: 32.0
  max_overlap_ratio: 0.02
  packing: "random"
  packing_friction: 0.1
  particles: 2500
  porosity: 0.42
  radius_ratio: 1.6
  seed: 1
contact:
  E_c_GPa: 82.108
  cohesion_MPa: 343.6305291875059
  damping_normal: 0.0
  damping_shear: 0.0
  friction_deg: 0.0
  interaction_range: 1.3
  ks_kn: 0.085
  new_contact_distance: "interaction_range"
  residual_friction_ratio: 0.3
  tensile_MPa: 78.8946757805495
