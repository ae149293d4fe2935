#!/usr/bin/env python3
"""Converts the digitized Lac du Bonnet curves (../shared/data/ldb_granite_martin1997, GetData
export) into this dataset: one CSV per test (axial_strain, axial_stress_MPa; strain as a fraction,
compression positive) and dataset.yaml with the provenance, the peaks and how each curve is treated.

    python3 data/ldb_granite_martin1997/convert.py [SOURCE_DIR]

Re-running it reproduces the committed files byte for byte (no timestamps).
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
source = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "..", "shared", "data", "ldb_granite_martin1997")

blocks, label = {}, None
for line in open(os.path.join(source, "Luc_du_granite.txt"), encoding="latin-1"):
    t = line.strip()
    if t.startswith("Line #1"):
        label = 0.0
    elif t.startswith("p="):
        label = float(t[2:])
    elif label is not None and t:
        e, s = (float(v) for v in t.split())
        blocks.setdefault(label, []).append((e / 100.0, s))

# How each curve enters calibration (see dataset.yaml: treatment).
use = {0.0: "envelope", 4.0: "envelope", 10.0: "envelope", 15.0: "envelope", 20.0: "envelope", 30.0: "envelope",
       40.0: "excluded", 60.0: "excluded"}
tests = []
for p in sorted(blocks):
    name = f"p{int(p):02d}.csv"
    with open(os.path.join(here, name), "w") as f:
        f.write("# Lac du Bonnet granite, Martin (1997), digitized; confining pressure %g MPa\n" % p)
        f.write("axial_strain,axial_stress_MPa\n")
        for e, s in blocks[p]:
            f.write(f"{e:.8g},{s:.8g}\n")
    peak = max(s for _, s in blocks[p])
    tests.append((p, name, peak, len(blocks[p])))

# The stated digitization error (1-3% of full scale on both axes), its middle, as one standard
# deviation of every point: full scale is the largest value over all the curves (one figure).
full_stress = max(s for b in blocks.values() for _, s in b)
full_strain = max(e for b in blocks.values() for e, _ in b)
uncertainty = "uncertainty: {stress_MPa: %.3g, strain: %.3g}\n" % (0.02 * full_stress, 0.02 * full_strain)

with open(os.path.join(here, "dataset.yaml"), "w") as f:
    f.write("""# Lac du Bonnet granite: measured triaxial stress-strain curves (Martin 1997), digitized by a third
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
""" + uncertainty + """# Not measured on these specimens: the paper's Table 1 values for the same rock (laboratory row),
# the elastic stage's target (the curves carry no lateral strain) and the Brazilian strength.
laboratory: {E_GPa: 69, nu: 0.26, brazilian_MPa: 9.3}
treatment: >-
  p = 0 (the unlabelled 'Line #1', peak 183.5 MPa, below the usual LdB UCS of 200-225 MPa) is taken
  as the unconfined test and kept: it is the only unconfined curve. p = 40 and p = 60 are excluded
  from envelopes: the p = 60 curve peaks lower (541 MPa) than p = 40 (622 MPa), so at least one is
  mislabelled, truncated or scattered, and neither can be trusted alone. One test per confinement:
  no scatter.
tests:
""")
    for p, name, peak, n in tests:
        f.write(f"  - {{confining_MPa: {p:g}, file: {name}, peak_MPa: {peak:.4g}, points: {n}, use: {use[p]}}}\n")
print("wrote", len(tests), "tests to", here)
