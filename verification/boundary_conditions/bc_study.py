#!/usr/bin/env python3
"""Boundary-condition study (issue 4): apparent E, nu and UCS of the default specimen under
rigid frictionless, rigid frictional (mu 0.1, 0.3, 0.5) and steel FEM platens (frictionless and
mu 0.3), on several packings, with the packing-to-packing scatter.

    verification/boundary_conditions/bc_study.py [--quick] [--jobs N] [--threads N] [--work DIR] [--out DIR]

--quick: 2 packings; default: 3 packings. Apparent values are what a laboratory reading the ram
would see: stress from the platen force, strain from the ram (platen back face) displacement, so a
deformable platen's own compression is in the strain; E and nu are the average over 40-60% of the
peak (summary.json E_GPa, nu: lateral strain of the boundary spheres over their own radial
positions). The internal gauge (central half of the height) is reported beside them: what strain
gauges on the specimen would read. --jobs N runs N cases at once (default: the number of cores,
each with --threads 1). Only the Python standard library is used.
"""
import concurrent.futures
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

CASES = [
    ("rigid, frictionless", ["--set", "platens.type=rigid", "--set", "platens.friction=0"]),
    ("rigid, mu 0.1", ["--set", "platens.type=rigid", "--set", "platens.friction=0.1"]),
    ("rigid, mu 0.3", ["--set", "platens.type=rigid", "--set", "platens.friction=0.3"]),
    ("rigid, mu 0.5", ["--set", "platens.type=rigid", "--set", "platens.friction=0.5"]),
    ("steel FEM, frictionless", ["--set", "platens.type=fem", "--set", "platens.friction=0"]),
    ("steel FEM, mu 0.3", ["--set", "platens.type=fem", "--set", "platens.friction=0.3"]),
]


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--work", default="bc-work")
    ap.add_argument("--out", default=os.path.join(here, "..", "results"))
    ap.add_argument("--rockdem", default=os.path.join(here, "..", "..", "build", "bin", "rockdem"))
    ap.add_argument("--packings-from", default="", help="reuse DIR/seedS/packing/packing.csv (e.g. the paper run's work dir)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    seeds = [1, 2] if a.quick else [1, 2, 3]
    n_threads = a.threads if a.threads > 0 else (1 if a.jobs > 1 else 0)
    threads = ["--threads", str(n_threads)] if n_threads > 0 else []
    os.makedirs(a.work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()

    def packing(seed):
        return os.path.join(a.packings_from or a.work, f"seed{seed}", "packing", "packing.csv")

    def pack(seed):
        subprocess.run([a.rockdem, "pack", "--set", f"specimen.seed={seed}", "--out", os.path.dirname(packing(seed))] + threads,
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def case(seed, k, extra):
        d = os.path.join(a.work, f"seed{seed}", f"case{k}")
        if os.path.exists(os.path.join(d, "summary.json")):
            return
        cmd = [a.rockdem, "run", "--set", "specimen.file=" + packing(seed), "--set", "output.vtk_frames=0"] + extra + ["--out", d] + threads
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            raise RuntimeError("failed: " + " ".join(cmd) + "\n" + p.stderr[-2000:])
        print(f"seed {seed} case {k}: done ({time.time() - t0:.0f} s)", file=sys.stderr)

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        list(pool.map(pack, [s for s in seeds if not os.path.exists(packing(s))]))
        futures = [pool.submit(case, seed, k, extra) for seed in seeds for k, (_, extra) in enumerate(CASES)]
        for f in futures:
            try:
                f.result()
            except RuntimeError as e:
                sys.exit(str(e))
    table = {name: [] for name, _ in CASES}
    for seed in seeds:
        for k, (name, extra) in enumerate(CASES):
            j = json.load(open(os.path.join(a.work, f"seed{seed}", f"case{k}", "summary.json")))
            g = j["moduli"]["gauge"]
            table[name].append({"seed": seed, "E_GPa": j["E_GPa"], "nu": j["nu"], "ucs_MPa": j["peak_axial_stress_MPa"],
                                "E_gauge_GPa": g["E_average_GPa"], "nu_gauge": g["nu_average"],
                                "seating_strain": j["seating_strain"], "wall_s": j["wall_s"]})
    cmd = "verification/boundary_conditions/bc_study.py" + (" --quick" if a.quick else "")
    stem = "bc_study" + ("_quick" if a.quick else "")
    json.dump({"command": cmd, "seeds": seeds, "cases": table}, open(os.path.join(a.out, stem + ".json"), "w"), indent=2)
    with open(os.path.join(a.out, stem + ".md"), "w") as f:
        f.write(f"# Boundary-condition study: apparent E, nu, UCS of the default specimen\n\nMade by `{cmd}` "
                f"({len(seeds)} packings, seeds {seeds}; {(time.time() - t0) / 60:.0f} min). Uniaxial, constant platen "
                "velocity, stress from the platen force, strain from the ram displacement. Steel platens: "
                "E 200 GPa, nu 0.3, 16 mm x 10 mm, Q1, 2 refinements.\n\n"
                "E and nu: average over 40-60% of the peak; ram strain and the boundary spheres' radial strain "
                "(each over its own radial position); gauge: the internal axial gauge over the central half and "
                "the boundary spheres between its planes.\n\n"
                "| platens | E (GPa) | nu | gauge E (GPa) | gauge nu | seating strain | UCS (MPa) | per packing E / nu / UCS |\n"
                "|---|---|---|---|---|---|---|---|\n")
        for name, rows in table.items():
            def ms(key):
                v = [r[key] for r in rows]
                return statistics.mean(v), (statistics.stdev(v) if len(v) > 1 else 0.0)
            (e, se), (n, sn), (u, su) = ms("E_GPa"), ms("nu"), ms("ucs_MPa")
            (eg, seg), (ng, sng), (st, sst) = ms("E_gauge_GPa"), ms("nu_gauge"), ms("seating_strain")
            per = "; ".join(f"{r['E_GPa']:.1f} / {r['nu']:.3f} / {r['ucs_MPa']:.1f}" for r in rows)
            f.write(f"| {name} | {e:.1f} +- {se:.1f} | {n:.3f} +- {sn:.3f} | {eg:.1f} +- {seg:.1f} | {ng:.3f} +- {sng:.3f} | "
                    f"{st:.1e} +- {sst:.0e} | {u:.1f} +- {su:.1f} | {per} |\n")
    print(open(os.path.join(a.out, stem + ".md")).read())


if __name__ == "__main__":
    main()
