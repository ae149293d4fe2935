# Lac du Bonnet granite: the laboratory properties of the paper's Table 1 (Wang & Tonon 2009, first
# row: E 69 GPa, nu 0.26, q_u 216 MPa, phi 59 deg, c 30 MPa, sigma_t 9.3 MPa (Brazilian)) as the
# envelope they imply: the Mohr-Coulomb line sigma_1 = 2 c cos(phi) / (1 - sin(phi)) + p (1 + sin(phi))
# / (1 - sin(phi)) = 216.4 + 13.00 p (MPa; its intercept reproduces q_u = 216), at the six
# confinements of the measured curves (data/ldb_granite_martin1997). The paper's Fig. 11 shows the
# experimental envelope it calibrated against but not its constants; this line is the one its
# Table 1 states (values rounded to 0.01 MPa).
name: ldb_table1_mohr_coulomb
rock: Lac du Bonnet granite
source: Wang & Tonon (2009), Table 1, experimental row (Mohr-Coulomb phi 59 deg, c 30 MPa)
laboratory: {E_GPa: 69, nu: 0.26, ucs_MPa: 216, phi_deg: 59, c_MPa: 30, brazilian_MPa: 9.3}
stress_measure: sigma_1
tests:
  - {confining_MPa: 0, peak_MPa: 216.35, use: envelope}
  - {confining_MPa: 4, peak_MPa: 268.36, use: envelope}
  - {confining_MPa: 10, peak_MPa: 346.38, use: envelope}
  - {confining_MPa: 15, peak_MPa: 411.39, use: envelope}
  - {confining_MPa: 20, peak_MPa: 476.40, use: envelope}
  - {confining_MPa: 30, peak_MPa: 606.42, use: envelope}
