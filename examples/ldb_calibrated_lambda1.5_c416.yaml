# Lac du Bonnet granite, calibrated on the default 2500-sphere specimen (seed 1) with the interaction
# range as the strength stage's structure lever (issue 12). lambda 1.5 instead of the paper's 1.3:
# the bond coordination 12.8 instead of 9.8 steepens the envelope (least-squares slope of peak
# sigma_1 against p: 7.7 at lambda 1.3, 10.5 at 1.45, 15.3 at 1.6; verification/results/
# envelope_sweep_lambda.md); E_c 48.2 GPa for E 69.5 GPa (elastic probe; nu 0.206, against 0.214 at
# lambda 1.3 and the laboratory's 0.26); T and c scaled from the lambda-1.3 calibration so that q_u
# lands near the target (every bond breaks in tension, Eq. 4, before the peak: the envelope scales
# with T). Eq. 9 over the six LdB points 0.115 (verification/results/envelope_sweep_lambda1.5.md),
# against 0.332 for the lambda-1.3 set (examples/ldb_calibrated_lambda1.3.yaml): 0.114 is the floor
# of any straight envelope on these points, and this model's envelope is nearly straight. On today's
# packings of seeds 1-3 (verification/results/ldb_calibrated_lambda1.5_c416.md): Eq. 9 0.102 / 0.111 / 0.084, q_u
# 194 +- 3.7 MPa, envelope phi 57.8 deg and c 29.1 MPa (LdB 59, 30), platen E 68.9 GPa over 40-60%,
# nu 0.22 there (0.26 out of reach). Superseded by examples/ldb_calibrated.yaml (c 170 MPa), which
# caps the high-confinement peaks by shear; the paper's own set stays the default of rockdem.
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
  E_c_GPa: 48.2
  cohesion_MPa: 416.0
  damping_normal: 0.0
  damping_shear: 0.0
  friction_deg: 50.270026901778515
  interaction_range: 1.5
  ks_kn: 0.085
  new_contact_distance: "interaction_range"
  residual_friction_ratio: 0.3
  tensile_MPa: 42.1
