# Lac du Bonnet granite, calibrated on the default 2500-sphere specimen (issue 12): the lambda-1.5
# set (examples/ldb_calibrated_lambda1.5_c416.yaml: the interaction range 1.5 for the envelope's
# slope, E_c 48.2 GPa for E 69.5 GPa, T 42.1 MPa for q_u) with the bond cohesion lowered from 416 to
# 170 MPa, so that shear failures (Eq. 5) cap the high-confinement peaks while the low-pressure
# ones, where every bond breaks in tension (Eq. 4) before the peak, stay as they were: the concave
# window of verification/results/envelope_sweep_cohesion.md (c 200 / 150 MPa leave 0 and 4 MPa
# alone and take 30 MPa down 2.5% / 11%). Found by the sweeps, not by the optimiser. On today's
# packings of seeds 1-3 (verification/results/ldb_calibrated.md): Eq. 9 over the six LdB points
# 0.071 / 0.109 / 0.076, of the mean envelope 0.079 (c 416: 0.102 / 0.111 / 0.084, mean 0.091);
# q_u 194 +- 3.7 MPa (LdB's curve 183.5), envelope phi 56.9 deg and c 30.1 MPa (LdB 59, 30),
# platen E 68.9 GPa and nu 0.22 over 40-60% of the peak (LdB 69 GPa, 0.26: nu out of reach without
# an effect; microcracks 0.1 give 0.262, verification/results/envelope_sweep_microcracks_c170.md).
# The paper's own set stays the default of rockdem.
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
  cohesion_MPa: 170.0
  damping_normal: 0.0
  damping_shear: 0.0
  friction_deg: 50.270026901778515
  interaction_range: 1.5
  ks_kn: 0.085
  new_contact_distance: "interaction_range"
  residual_friction_ratio: 0.3
  tensile_MPa: 42.1
