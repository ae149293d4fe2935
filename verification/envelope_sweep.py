#!/usr/bin/env python3
"""One input key against the failure envelope (issues 12, 13): what does a parameter of the model
(an effect's strength, the interaction range lambda, a bond strength) do to the peaks, the rise of
strength with confinement (the slope the calibrated base model lacks on Lac du Bonnet), the
elastic constants and the bond failures by mode?

    verification/envelope_sweep.py --sweep KEY=V1,V2,... [--quick] [--input YAML] [--packing CSV]
        [--pressures-MPa 0,10,30] [--set KEY=VALUE ... --tag NAME] [--target DATASET]
        [--jobs N] [--work DIR] [--out DIR] [--rockdem EXE]

Each (value, p) is one `rockdem run` of the input (default examples/ldb_calibrated.yaml, the
calibrated Lac du Bonnet set of issue 12) on one packing (default: `rockdem pack` of the input's
specimen), uniaxial at p = 0 and triaxial (membrane) otherwise, to 3% axial strain or 70% of the
peak after it, with KEY = the value (any `rockdem run --set` key, e.g.
effects.rolling_resistance.rolling_friction or contact.interaction_range). The bonds are made at
the run's start from the packing, so lambda is swept on one packing; E and nu are the uniaxial
run's (summary.json's E_GPa, nu: the platen average over 40-60% of the peak on the first rise) and
the bond coordination 2 bonds / spheres.
Measured from history.csv: the peak deviator (mean of the two platens' stress minus p) and the
ram strain at it; the bond failures by mode (Eqs. 4, 5) and the residual slips counted to the peak;
the ram strain past the peak at which the deviator first falls to 80% of the peak (the post-peak's
steepness); the least-squares slope of peak sigma_1 against p over the pressures.
--set: further input keys for every run (e.g. contact.residual_friction_ratio=1), with --tag naming
the runs and the report (envelope_sweep_TAG). --target: a dataset (data/NAME/dataset.yaml) whose
tests at the swept pressures give Eq. 9 for each value, sqrt(sum ((s1_exp - s1_sim) / s1_exp)^2)
over those pressures (sigma_1 = the dataset's peak, plus p where its stress_measure is the
deviator). --quick: the 300-sphere specimen of the tests. A run whose summary.json exists in --work
is read, not run again. Writes envelope_sweep[_quick][_TAG].{md,json} into --out. Python standard
library.
"""
import argparse
import concurrent.futures
import csv
import json
import os
import re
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


def eq9(measured, simulated):
    """Eq. 9: sqrt(sum ((sigma_1exp - sigma_1sim) / sigma_1exp)^2) over the points (the C++ twin is
    calibration::envelope_misfit)."""
    return sum(((m - s) / m) ** 2 for m, s in zip(measured, simulated)) ** 0.5


def read_target(dataset_dir):
    """The peak sigma_1 of each test by confinement, from the flow-mapped test lines of dataset.yaml
    (the format make-dataset and data/*/convert.py write)."""
    text = open(os.path.join(dataset_dir, "dataset.yaml")).read()
    measure = re.search(r"^stress_measure:\s*(\w+)", text, re.M)
    deviator = measure is not None and measure.group(1) == "deviator"
    peaks = {}
    for m in re.finditer(r"^\s*-\s*\{([^}]*)\}", text, re.M):
        fields = dict(kv.split(":", 1) for kv in m.group(1).split(",") if ":" in kv)
        fields = {k.strip(): v.strip() for k, v in fields.items()}
        if "confining_MPa" in fields and "peak_MPa" in fields:
            p = float(fields["confining_MPa"])
            peaks[p] = float(fields["peak_MPa"]) + (p if deviator else 0.0)
    if not peaks:
        sys.exit(f"envelope_sweep: {dataset_dir}/dataset.yaml has no test with confining_MPa and peak_MPa")
    return peaks


def straight_envelope_floor(pressures, sigma1):
    """The least Eq. 9 any straight envelope sigma_1 = q + s p reaches on the target's points: Eq. 9
    squared is a least-squares problem in (q, s) with weights 1 / sigma_1^2, solved by its normal
    equations. A model whose envelope is straight cannot score below it."""
    w = [1.0 / v ** 2 for v in sigma1]
    sw, sp, spp = sum(w), sum(wi * p for wi, p in zip(w, pressures)), sum(wi * p * p for wi, p in zip(w, pressures))
    sy, spy = sum(wi * v for wi, v in zip(w, sigma1)), sum(wi * p * v for wi, p, v in zip(w, pressures, sigma1))
    det = sw * spp - sp * sp
    q, k = (spp * sy - sp * spy) / det, (sw * spy - sp * sy) / det
    return sum(((v - q - k * p) / v) ** 2 for p, v in zip(pressures, sigma1)) ** 0.5, q, k


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.join(here, "..")
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sweep", required=True, help="KEY=V1,V2,...: the input key and its values")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--input", default=os.path.join(root, "examples", "ldb_calibrated.yaml"))
    ap.add_argument("--packing", default="")
    ap.add_argument("--pressures-MPa", dest="pressures", default="0,10,30")
    ap.add_argument("--target", default="")
    ap.add_argument("--work", default="envelope-sweep-work")
    ap.add_argument("--out", default=os.path.join(here, "results"))
    ap.add_argument("--rockdem", default=os.path.join(root, "build", "bin", "rockdem"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--tag", default="")
    a = ap.parse_args()
    if "=" not in a.sweep:
        sys.exit("envelope_sweep: --sweep needs KEY=V1,V2,... (e.g. contact.interaction_range=1.3,1.45,1.6)")
    if a.sets and not a.tag:
        sys.exit("envelope_sweep: --set needs --tag (the runs and the report are named by it)")
    key, values_text = a.sweep.split("=", 1)
    try:
        values = [float(v) for v in values_text.split(",")]
        pressures = [float(v) for v in a.pressures.split(",")]
    except ValueError:
        sys.exit("envelope_sweep: --sweep values and --pressures-MPa must be comma-separated numbers")
    if any(p < 0.0 for p in pressures) or len(set(pressures)) < 2:
        sys.exit("envelope_sweep: at least two distinct --pressures-MPa >= 0")
    target = read_target(a.target) if a.target else None
    if target is not None and any(p not in target for p in pressures):
        sys.exit(f"envelope_sweep: {a.target} has tests at {sorted(target)} MPa, not at every --pressures-MPa")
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
    short = key.split(".")[-1]

    def run(value, p):
        d = os.path.join(a.work, f"{a.tag}{short}{value:g}_p{p:g}")
        if not os.path.exists(os.path.join(d, "summary.json")):
            kind = "uniaxial" if p == 0 else "triaxial"
            cmd = [a.rockdem, "run", a.input, "--threads", "1" if a.jobs > 1 else "2", "-o", d,
                   "--set", f"specimen.file={packing}", "--set", f"test.type={kind}", "--set", f"test.confining_MPa={p:g}",
                   "--set", "test.max_strain=0.03"] + spec + ["--set", f"{key}={value:g}"]
            with open(d + ".log", "w") as log:
                subprocess.run(cmd, check=True, stdout=log, stderr=subprocess.STDOUT)
        m = measure(d, p)
        summary = json.load(open(os.path.join(d, "summary.json")))
        m.update({k: summary[k] for k in ("wall_s", "E_GPa", "nu", "n_bonds", "n_particles")})
        return value, p, m

    # The highest confinements run longest: start them first.
    order = sorted([(v, p) for v in values for p in pressures], key=lambda c: -c[1])
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        results = list(pool.map(lambda c: run(*c), order))
    cases = []
    for v in values:
        tests = sorted((r for vv, _, r in results if vv == v), key=lambda t: t["p_MPa"])
        sigma1 = [t["peak_deviator_MPa"] + t["p_MPa"] for t in tests]
        base = next((t for t in tests if t["p_MPa"] == min(pressures)), tests[0])
        case = {"value": v, "tests": tests, "envelope_slope": slope([t["p_MPa"] for t in tests], sigma1),
                "E_GPa": base["E_GPa"], "nu": base["nu"], "bond_coordination": 2.0 * base["n_bonds"] / base["n_particles"]}
        if target is not None:
            case["eq9"] = eq9([target[t["p_MPa"]] for t in tests], sigma1)
        cases.append(case)
    out = {"input": os.path.relpath(a.input, root), "packing": describe_packing(packing), "quick": a.quick,
           "key": key, "pressures_MPa": pressures, "set": a.sets, "target": a.target or None,
           "target_sigma1_MPa": None if target is None else {f"{p:g}": target[p] for p in pressures},
           "target_slope": None if target is None else slope(pressures, [target[p] for p in pressures]),
           "straight_envelope_floor": None if target is None else dict(zip(
               ("eq9", "q_MPa", "slope"), straight_envelope_floor(pressures, [target[p] for p in pressures]))),
           "cases": cases, "wall_s": time.time() - t0, "runs_wall_s": sum(r["wall_s"] for _, _, r in results)}
    name = "envelope_sweep" + ("_quick" if a.quick else "") + (f"_{a.tag}" if a.tag else "")
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, name + ".json"), "w") as f:
        json.dump(out, f, indent=1)
    with open(os.path.join(a.out, name + ".md"), "w") as f:
        f.write(f"# {key} against the envelope\n\n")
        f.write(f"`verification/envelope_sweep.py --sweep {a.sweep}{' --quick' if a.quick else ''} --pressures-MPa "
                f"{a.pressures}{''.join(' --set ' + kv for kv in a.sets)}{' --target ' + a.target if a.target else ''}"
                f"{' --tag ' + a.tag if a.tag else ''}`: input `{out['input']}`, one packing ({out['packing']})"
                f"{''.join(', ' + kv for kv in a.sets)}. Peak: the deviator (mean platen stress minus p) and the ram "
                "strain at it; failures counted to the peak (Eq. 4 tensile / Eq. 5 shear); post-peak: ram strain past "
                "the peak to 80% of it; slope: least squares of peak sigma_1 against p; E, nu: the uniaxial run's "
                "(platen average over 40-60% of the peak); coordination: 2 bonds / spheres at the start.")
        if target is not None:
            f.write(f" Eq. 9 against `{a.target}` at these pressures (its sigma_1: "
                    + ", ".join(f"{target[p]:.1f}" for p in pressures) + f" MPa; slope {out['target_slope']:.2f}). "
                    f"No straight envelope scores below {out['straight_envelope_floor']['eq9']:.3f} on these points "
                    f"(the best line: q {out['straight_envelope_floor']['q_MPa']:.1f} MPa, slope "
                    f"{out['straight_envelope_floor']['slope']:.2f}).")
        f.write("\n\n| " + short + " | " + " | ".join(f"peak at {p:g} MPa (MPa)" for p in pressures) +
                " | slope |" + (" Eq. 9 |" if target is not None else "") +
                " E (GPa) | nu | coordination | tensile / shear failures to peak | residual slips to peak | post-peak strain to 80% |\n")
        f.write("|---" * (len(pressures) + 8 + (target is not None)) + "|\n")
        for c in cases:
            t = c["tests"]
            fmt = lambda v: "-" if v is None else f"{v:.5f}"
            f.write(f"| {c['value']:g} | " + " | ".join(f"{x['peak_deviator_MPa']:.1f}" for x in t) +
                    f" | {c['envelope_slope']:.2f} |" + (f" {c['eq9']:.3f} |" if target is not None else "") +
                    f" {c['E_GPa']:.1f} | {c['nu']:.3f} | {c['bond_coordination']:.2f} | " +
                    ", ".join(f"{x['tensile_failures_to_peak']} / {x['shear_failures_to_peak']}" for x in t) +
                    " | " + ", ".join(str(x["residual_slips_to_peak"]) for x in t) +
                    " | " + ", ".join(fmt(x["post_peak_strain_to_80_percent"]) for x in t) + " |\n")
        f.write(f"\nThe runs' wall times summed: {out['runs_wall_s']:.0f} s (this invocation {out['wall_s']:.0f} s; a run found "
                "in --work is read, not run).\n")
    print(f"wrote {os.path.join(a.out, name)}.{{md,json}}")


if __name__ == "__main__":
    main()
