# Lac du Bonnet granite, the lambda-1.5 set (examples/ldb_calibrated.yaml) with the bond cohesion
# lowered from 416 to 170 MPa so that shear failures (Eq. 5) cap the high-confinement peaks while
# the low-pressure ones, where every bond breaks in tension (Eq. 4), stay as they were: the
# concave window of verification/results/envelope_sweep_cohesion.md (c 200 and 150 MPa leave
# 0 and 4 MPa alone and take 30 MPa down 2.5% and 11%). On the default specimen's seed-1 packing
# Eq. 9 over the six LdB points 0.071 (calibrate --start input, evaluation 1; the lambda-1.5 set:
# 0.115). Found by the sweeps, not by the optimiser (issue 12).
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
