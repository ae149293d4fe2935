# Lac du Bonnet granite, calibrated on the default 2500-sphere specimen (seed 1) by
#   calibrate --target data/ldb_granite_martin1997 --stage strength --set contact.E_c_GPa=82.108 --budget 20 --jobs 2
# stopped at 14 envelopes (report: verification/results/calibration_ldb/). The best so far, NOT the
# paper's 5%: Eq. 9 0.332 (q_u 231 MPa against 183.5; the envelope's least-squares slope 7.7 against 11.2, out of
# reach on this packing). E 69.0 GPa, nu 0.214 (equilibrium probe; nu 0.26 needs lambda 1.11, which
# costs ~40% of the strength). The paper's own set stays the default of rockdem.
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
  cohesion_MPa: 746.403951765697
  damping_normal: 0.0
  damping_shear: 0.0
  friction_deg: 50.270026901778515
  interaction_range: 1.3
  ks_kn: 0.085
  new_contact_distance: "interaction_range"
  residual_friction_ratio: 0.3
  tensile_MPa: 75.63410342388333
