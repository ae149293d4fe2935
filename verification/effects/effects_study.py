#!/usr/bin/env python3
"""Effect study (issue 11): what the effects without a closed-form signature do to the laboratory
numbers of the default specimen, and the Brazilian test against direct tension.

    verification/effects/effects_study.py [--quick] [--jobs N] [--work DIR] [--out DIR] [--rockdem EXE]

Cases, all with the paper's micro parameters (the defaults) on one packing (seed 1):
  - uniaxial compression and direct tension, base model and with bond moments (bending and
    twisting springs of the beam the bond's normal spring implies, beta_b = beta_t = 1, moment
    contribution 1);
  - the same with moment contribution 0 (the springs' stiffness alone, the moments break no bond);
  - the Brazilian test on a disc of the specimen's diameter and half its diameter as thickness
    (the default 2500-sphere cylinder has 16 x 32 mm, the disc 16 x 8 mm, 625 spheres), base and
    with bond moments.
Measured: E and nu (platen strain and internal gauge, least squares over 40-60% of the peak,
summary.json moduli), UCS (peak axial stress), direct tensile strength (peak tensile platen
stress), Brazilian strength 2 P_max / (pi D t), the ratios UCS / sigma_t and sigma_B / sigma_t.
--quick: the 300-sphere specimen of the tests (8 x 16 mm) and their 400-sphere 12 x 6 mm disc.
--jobs N runs N cases at once (default: the number of cores, each with --threads 1). Writes
effects_study[_quick].{md,json} into --out. Only the Python standard library is used.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import time

BOND_MOMENTS = ["--set", "effects.bond_moments.bending_stiffness_factor=1",
                "--set", "effects.bond_moments.twisting_stiffness_factor=1"]
STIFFNESS_ONLY = ["--set", "effects.bond_moments.moment_contribution=0"]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--work", default="effects-work")
    ap.add_argument("--out", default=os.path.join(here, "..", "results"))
    ap.add_argument("--rockdem", default=os.path.join(here, "..", "..", "build", "bin", "rockdem"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    if a.quick:
        spec = {"particles": 300, "diameter_mm": 8.0, "height_mm": 16.0, "porosity": 0.44, "max_overlap_ratio": 0.08}
    else:
        spec = {"particles": 2500, "diameter_mm": 16.0, "height_mm": 32.0}
    # The disc: the cylinder's diameter, half of it as thickness, spheres of the same size; quick: the
    # 400-sphere 12 x 6 mm disc of the tests (75 spheres in 8 x 4 mm would be too coarse).
    # The thin disc's walls leave its packing denser at the same porosity: at the default porosity
    # its largest overlap reaches 7% of a radius, so it is accepted up to 8% (as the tests' specimen).
    disc = dict(spec, particles=spec["particles"] // 4, height_mm=spec["diameter_mm"] / 2, max_overlap_ratio=0.08)
    if a.quick:
        disc = dict(spec, particles=400, diameter_mm=12.0, height_mm=6.0)
    sets = lambda d: sum((["--set", f"specimen.{k}={v}"] for k, v in d.items()), [])
    threads = ["--threads", "1"] if a.jobs > 1 else []
    os.makedirs(a.work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    packings = {"cylinder": (os.path.join(a.work, "cylinder"), spec), "disc": (os.path.join(a.work, "disc"), disc)}
    cases = [
        ("base", "uniaxial", "cylinder", ["--set", "test.type=uniaxial", "--set", "test.max_strain=0.02"]),
        ("base", "tension", "cylinder", ["--set", "test.type=tension", "--set", "test.max_strain=0.005"]),
        ("base", "brazilian", "disc", ["--set", "test.type=brazilian", "--set", "test.max_strain=0.02"]),
        ("bond_moments", "uniaxial", "cylinder", ["--set", "test.type=uniaxial", "--set", "test.max_strain=0.02"] + BOND_MOMENTS),
        ("bond_moments", "tension", "cylinder", ["--set", "test.type=tension", "--set", "test.max_strain=0.005"] + BOND_MOMENTS),
        ("bond_moments", "brazilian", "disc", ["--set", "test.type=brazilian", "--set", "test.max_strain=0.02"] + BOND_MOMENTS),
    ]
    # The same springs with moments that never break a bond: what the stiffness alone does.
    cases += [("bond_moments_stiffness_only", t, pk, extra + STIFFNESS_ONLY)
              for m, t, pk, extra in cases if m == "bond_moments"]

    def pack(name):
        d, s = packings[name]
        if not os.path.exists(os.path.join(d, "packing.csv")):
            subprocess.run([a.rockdem, "pack"] + sets(s) + ["--out", d] + threads, check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def run(case):
        model, test, packing, extra = case
        d = os.path.join(a.work, f"{model}_{test}")
        if not os.path.exists(os.path.join(d, "summary.json")):
            _, s = packings[packing]
            cmd = ([a.rockdem, "run"] + sets(s) + ["--set", "specimen.file=" + os.path.join(packings[packing][0], "packing.csv"),
                   "--set", "output.vtk_frames=0"] + extra + ["--out", d] + threads)
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            if p.returncode != 0:
                raise RuntimeError("failed: " + " ".join(cmd) + "\n" + p.stderr[-2000:])
            print(f"{model} {test}: done ({time.time() - t0:.0f} s)", file=sys.stderr)
        return json.load(open(os.path.join(d, "summary.json")))

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        list(pool.map(pack, packings))
        results = list(pool.map(run, cases))
    table = {}
    for (model, test, _, _), j in zip(cases, results):
        row = table.setdefault(model, {})
        if test == "uniaxial":
            row.update(E_platen_GPa=j["E_GPa"], nu_platen=j["nu"], E_gauge_GPa=j["moduli"]["gauge"]["E_average_GPa"],
                       nu_gauge=j["moduli"]["gauge"]["nu_average"], ucs_MPa=j["peak_axial_stress_MPa"],
                       crack_initiation_MPa=j["crack_initiation_stress_MPa"], uniaxial_wall_s=j["wall_s"])
        elif test == "tension":
            row.update(tensile_MPa=j["tensile_strength_MPa"], tension_wall_s=j["wall_s"])
        else:
            row.update(brazilian_MPa=j["tensile_strength_MPa"], brazilian_wall_s=j["wall_s"])
    for row in table.values():
        row["ucs_over_tensile"] = row["ucs_MPa"] / row["tensile_MPa"]
        row["brazilian_over_tensile"] = row["brazilian_MPa"] / row["tensile_MPa"]
    name = "effects_study_quick" if a.quick else "effects_study"
    out = {"specimen": spec, "disc": disc, "cases": table,
           "command": "verification/effects/effects_study.py" + (" --quick" if a.quick else ""),
           "wall_s": time.time() - t0}
    json.dump(out, open(os.path.join(a.out, name + ".json"), "w"), indent=2)
    cols = [("E_platen_GPa", "E platen (GPa)"), ("nu_platen", "nu platen"), ("E_gauge_GPa", "E gauge (GPa)"),
            ("nu_gauge", "nu gauge"), ("ucs_MPa", "UCS (MPa)"), ("crack_initiation_MPa", "crack init. (MPa)"),
            ("tensile_MPa", "direct tension (MPa)"), ("brazilian_MPa", "Brazilian (MPa)"),
            ("ucs_over_tensile", "UCS / sigma_t"), ("brazilian_over_tensile", "sigma_B / sigma_t")]
    with open(os.path.join(a.out, name + ".md"), "w") as f:
        f.write(f"# Effect study{' (quick)' if a.quick else ''}\n\n`{out['command']}`: cylinder {spec}, disc {disc}; "
                "paper micro parameters; E, nu least squares over 40-60% of the peak (platen: ram strain, gauge: "
                "central half of the height); Brazilian 2 P_max / (pi D t) between flat frictionless platens.\n\n")
        f.write("| model | " + " | ".join(c[1] for c in cols) + " |\n|---|" + "---|" * len(cols) + "\n")
        for model, row in table.items():
            f.write(f"| {model} | " + " | ".join(f"{row[c[0]]:.3g}" for c in cols) + " |\n")
        f.write("\nbond_moments: beta_b = beta_t = 1, moment contribution 1 (the moments' rim stress counts against T "
                "and c, Eqs. 4-5); bond_moments_stiffness_only: the same springs, moment contribution 0 (moments never "
                f"break a bond). Wall time {out['wall_s']:.0f} s.\n")
    print(open(os.path.join(a.out, name + ".md")).read())


if __name__ == "__main__":
    main()
