# Lac du Bonnet granite: measured triaxial stress-strain curves (Martin 1997), digitized by a third
# party. Made by convert.py from ../shared/data/ldb_granite_martin1997 (see its README for the source
# repository and commit); do not edit by hand.
name: ldb_granite_martin1997
rock: Lac du Bonnet granite
source: >-
  Martin C.D. (1997), The effect of cohesion loss and stress path on brittle rock strength, Can.
  Geotech. J. 34(5):698-725; curves digitized (GetData 2.22, 2020) in the public repository
  hhutyou/MPFM_Constitutive_Relation at e03e2b5a49f7d54261d1e9a6b9308f2b90b21aec, used by You et
  al. (2021), Comput. Methods Appl. Mech. Eng.
units: {axial_strain: fraction (compression positive), axial_stress_MPa: MPa, confining_MPa: MPa}
# The ordinate is unconfirmed (sigma_1 or sigma_1 - p). Every curve starts at (0, 0), which a
# deviator does and a sigma_1 curve counted from the start of axial loading also does. Taken as the
# deviator: peak + p then lies 5-8% below the Mohr-Coulomb line of the paper's Table 1 (q_u 216 MPa,
# phi 59 deg, c 30 MPa: sigma_1 = 216.4 + 13.0 p) at p = 4-20 MPa and 14% at 30 MPa; read as
# sigma_1 the peaks would lie 7-12% and 19% below it. Calibration reads stress_measure.
stress_measure: deviator
# How the axial strain was measured is not stated by the digitized source (Martin 1997 used strain
# gauges and LVDTs; which one the figure plots is unconfirmed).
strain_measure: unknown
digitization_error: 1-3% of full scale on both axes
# One standard deviation of a point: 2% (the middle of 1-3%) of the figure's full scale.
uncertainty: {stress_MPa: 12.4, strain: 0.000217}
# Not measured on these specimens: the paper's Table 1 values for the same rock (laboratory row),
# the elastic stage's target (the curves carry no lateral strain) and the Brazilian strength.
laboratory: {E_GPa: 69, nu: 0.26, brazilian_MPa: 9.3}
treatment: >-
  p = 0 (the unlabelled 'Line #1', peak 183.5 MPa, below the usual LdB UCS of 200-225 MPa) is taken
  as the unconfined test and kept: it is the only unconfined curve. p = 40 and p = 60 are excluded
  from envelopes: the p = 60 curve peaks lower (541 MPa) than p = 40 (622 MPa), so at least one is
  mislabelled, truncated or scattered, and neither can be trusted alone. One test per confinement:
  no scatter.
tests:
  - {confining_MPa: 0, file: p00.csv, peak_MPa: 183.5, points: 51, use: envelope}
  - {confining_MPa: 4, file: p04.csv, peak_MPa: 250.3, points: 66, use: envelope}
  - {confining_MPa: 10, file: p10.csv, peak_MPa: 315.1, points: 74, use: envelope}
  - {confining_MPa: 15, file: p15.csv, peak_MPa: 373.8, points: 91, use: envelope}
  - {confining_MPa: 20, file: p20.csv, peak_MPa: 420.3, points: 90, use: envelope}
  - {confining_MPa: 30, file: p30.csv, peak_MPa: 488.8, points: 81, use: envelope}
  - {confining_MPa: 40, file: p40.csv, peak_MPa: 621.5, points: 119, use: excluded}
  - {confining_MPa: 60, file: p60.csv, peak_MPa: 541.3, points: 109, use: excluded}
