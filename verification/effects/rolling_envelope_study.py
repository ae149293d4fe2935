#!/usr/bin/env python3
"""Rolling resistance against the envelope (issues 12, 13): does the rolling friction of broken
contacts raise the rise of strength with confinement that the calibrated base model lacks?

    verification/effects/rolling_envelope_study.py [--quick] [--input YAML] [--packing CSV]
        [--mu 0,0.1,0.3,0.6] [--pressures-MPa 0,10,30] [--set KEY=VALUE ... --tag NAME]
        [--jobs N] [--work DIR] [--out DIR] [--rockdem EXE]

Each (mu_r, p) is one `rockdem run` of the input (default examples/ldb_calibrated.yaml, the
calibrated Lac du Bonnet set of issue 12) on one packing (default: `rockdem pack` of the input's
specimen), uniaxial at p = 0 and triaxial (membrane) otherwise, to 3% axial strain or 70% of the
peak after it, with effects.rolling_resistance.rolling_friction = mu_r (k_r = K_s R_r^2).
Measured from history.csv: the peak deviator (mean of the two platens' stress minus p) and the
ram strain at it; the bond failures by mode (Eqs. 4, 5) and the residual slips counted to the peak;
the ram strain past the peak at which the deviator first falls to 80% of the peak (the post-peak's
steepness); the least-squares slope of peak sigma_1 against p over the pressures.
--set: further input keys for every run (e.g. contact.residual_friction_ratio=1), with --tag naming
the runs and the report (rolling_envelope_study_TAG). --quick: the 300-sphere specimen of the tests. A run whose summary.json exists in --work is read,
not run again. Writes rolling_envelope_study[_quick].{md,json} into --out. Python standard library.
"""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import time

QUICK = {"particles": 300, "diameter_mm": 8.0, "height_mm": 16.0, "porosity": 0.44, "max_overlap_ratio": 0.08}


def measure(run_dir, p_mpa):
    rows = [r for r in csv.DictReader(open(os.path.join(run_dir, "history.csv"))) if r["stage"] != "confinement"]
    strain = [float(r["axial_strain"]) for r in rows]
    dev = [0.5 * (float(r["axial_stress_top_MPa"]) + float(r["axial_stress_bottom_MPa"])) - float(r["confining_MPa"])
           for r in rows]
    ip = max(range(len(dev)), key=lambda i: dev[i])
    e80 = next((strain[i] for i in range(ip, len(dev)) if dev[i] < 0.8 * dev[ip]), None)
    at = rows[ip]
    return {"p_MPa": p_mpa, "peak_deviator_MPa": dev[ip], "strain_at_peak": strain[ip],
            "tensile_failures_to_peak": int(at["n_tensile_failures"]), "shear_failures_to_peak": int(at["n_shear_failures"]),
            "residual_slips_to_peak": int(at["n_residual_slips"]),
            "post_peak_strain_to_80_percent": None if e80 is None else e80 - strain[ip]}


def describe_packing(csv_path):
    """The packing by what made it (packing.json beside the CSV, as `rockdem pack` writes it)."""
    meta = os.path.join(os.path.dirname(csv_path), "packing.json")
    if not os.path.exists(meta):
        return csv_path
    m = json.load(open(meta))
    spec, contact = m["parameters"]["specimen"], m["parameters"]["contact"]
    return (f"{m['n_particles']} spheres, {spec['diameter_mm']:g} x {spec['height_mm']:g} mm, seed {spec['seed']}, "
            f"porosity {spec['porosity']:g}, packed at E_c {contact['E_c_GPa']:g} GPa")


def slope(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.join(here, "..", "..")
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--input", default=os.path.join(root, "examples", "ldb_calibrated.yaml"))
    ap.add_argument("--packing", default="")
    ap.add_argument("--mu", default="0,0.1,0.3,0.6")
    ap.add_argument("--pressures-MPa", dest="pressures", default="0,10,30")
    ap.add_argument("--work", default="rolling-work")
    ap.add_argument("--out", default=os.path.join(here, "..", "results"))
    ap.add_argument("--rockdem", default=os.path.join(root, "build", "bin", "rockdem"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--tag", default="")
    a = ap.parse_args()
    if a.sets and not a.tag:
        sys.exit("rolling_envelope_study: --set needs --tag (the runs and the report are named by it)")
    mus = [float(v) for v in a.mu.split(",")]
    pressures = [float(v) for v in a.pressures.split(",")]
    if any(not 0.0 <= m <= 1.0 for m in mus) or any(p < 0.0 for p in pressures) or len(set(pressures)) < 2:
        sys.exit("rolling_envelope_study: --mu values in [0, 1], at least two distinct --pressures-MPa >= 0")
    spec = sum((["--set", f"specimen.{k}={v}"] for k, v in QUICK.items()), []) if a.quick else []
    spec += sum((["--set", kv] for kv in a.sets), [])
    os.makedirs(a.work, exist_ok=True)
    t0 = time.time()
    packing = a.packing
    if not packing:
        pk = os.path.join(a.work, "packing")
        if not os.path.exists(os.path.join(pk, "packing.csv")):
            subprocess.run([a.rockdem, "pack", a.input, "-o", pk] + spec, check=True, stdout=subprocess.DEVNULL)
        packing = os.path.join(pk, "packing.csv")

    def run(mu, p):
        d = os.path.join(a.work, f"{a.tag}mu{mu:g}_p{p:g}")
        if not os.path.exists(os.path.join(d, "summary.json")):
            kind = "uniaxial" if p == 0 else "triaxial"
            cmd = [a.rockdem, "run", a.input, "--threads", "1" if a.jobs > 1 else "2", "-o", d,
                   "--set", f"specimen.file={packing}", "--set", f"test.type={kind}", "--set", f"test.confining_MPa={p:g}",
                   "--set", "test.max_strain=0.03", "--set", f"effects.rolling_resistance.rolling_friction={mu:g}"] + spec
            with open(d + ".log", "w") as log:
                subprocess.run(cmd, check=True, stdout=log, stderr=subprocess.STDOUT)
        m = measure(d, p)
        m["wall_s"] = json.load(open(os.path.join(d, "summary.json")))["wall_s"]
        return mu, p, m

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        results = list(pool.map(lambda c: run(*c), [(m, p) for m in mus for p in pressures]))
    by_mu = {m: [r for mm, _, r in results if mm == m] for m in mus}
    out = {"input": os.path.relpath(a.input, root), "packing": describe_packing(packing), "quick": a.quick, "pressures_MPa": pressures,
           "set": a.sets,
           "cases": [{"rolling_friction": m, "tests": by_mu[m],
                      "envelope_slope": slope(pressures, [t["peak_deviator_MPa"] + t["p_MPa"] for t in by_mu[m]])}
                     for m in mus],
           "wall_s": time.time() - t0, "runs_wall_s": sum(r["wall_s"] for _, _, r in results)}
    name = "rolling_envelope_study" + ("_quick" if a.quick else "") + (f"_{a.tag}" if a.tag else "")
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, name + ".json"), "w") as f:
        json.dump(out, f, indent=1)
    with open(os.path.join(a.out, name + ".md"), "w") as f:
        f.write("# Rolling resistance against the envelope\n\n")
        f.write(f"`verification/effects/rolling_envelope_study.py{' --quick' if a.quick else ''} --mu {a.mu} --pressures-MPa "
                f"{a.pressures}{''.join(' --set ' + kv for kv in a.sets)}{' --tag ' + a.tag if a.tag else ''}`: input `{out['input']}`, "
                f"one packing ({out['packing']})"
                f"{''.join(', ' + kv for kv in a.sets)}; mu_r the rolling friction of "
                "unbonded contacts (k_r = K_s R_r^2). Peak: the deviator (mean platen stress minus p) and the ram strain at "
                "it; failures counted to the peak; post-peak: ram strain past the peak to 80% of it; slope: least squares of "
                "peak sigma_1 against p.\n\n")
        f.write("| mu_r | " + " | ".join(f"peak at {p:g} MPa (MPa)" for p in pressures) +
                " | slope | tensile / shear failures to peak | residual slips to peak | post-peak strain to 80% |\n")
        f.write("|---" * (len(pressures) + 5) + "|\n")
        for c in out["cases"]:
            t = c["tests"]
            fmt = lambda v: "-" if v is None else f"{v:.5f}"
            f.write(f"| {c['rolling_friction']:g} | " + " | ".join(f"{x['peak_deviator_MPa']:.1f}" for x in t) +
                    f" | {c['envelope_slope']:.2f} | " + ", ".join(f"{x['tensile_failures_to_peak']} / {x['shear_failures_to_peak']}" for x in t) +
                    " | " + ", ".join(str(x["residual_slips_to_peak"]) for x in t) +
                    " | " + ", ".join(fmt(x["post_peak_strain_to_80_percent"]) for x in t) + " |\n")
        f.write(f"\nThe runs' wall times summed: {out['runs_wall_s']:.0f} s (this invocation {out['wall_s']:.0f} s; a run found "
                "in --work is read, not run).\n")
    print(f"wrote {os.path.join(a.out, name)}.{{md,json}}")


if __name__ == "__main__":
    main()
