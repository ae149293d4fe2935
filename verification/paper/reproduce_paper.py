#!/usr/bin/env python3
"""Reproduce Wang & Tonon (2009), Table 1 and Figs 11, 12, 16, with the seed's micro parameters.

For each packing (a seed of the radius-expansion packing, Section 2.1) it runs, with `rockdem`:
  - a uniaxial test (E, nu, q_u, crack counts against strain: Fig 16),
  - triaxial tests at the confinements of a 6-point envelope (Fig 11, 12; the envelope includes
    the uniaxial point), the confinements of the measured Lac du Bonnet curves (data/, Martin 1997),
  - a direct tension test (Section 4.4: sigma_t),
and writes the table with the packing-to-packing scatter beside the paper's values.

    verification/paper/reproduce_paper.py [--quick] [--jobs N] [--threads N] [--work DIR] [--out DIR]

--params FILE: another micro parameter set (a rockdem input file, e.g. examples/ldb_calibrated.yaml)
instead of the paper's, its tables named after --name (default: the file's stem); the packings
are still made from the default specimen with seeds 1-5, so a set calibrated on seed 1 is tested
on four packings it was not fitted to.
--quick: 2 packings, confinements 0/10/30 MPa (a check that the pipeline works, ~10 min).
--packings N: seeds 1..N (N >= 2) instead of 5 (or --quick's 2).
Default: 5 packings, 0/4/10/15/20/30 MPa. --jobs N runs N tests at once (each with --threads 1
unless --threads is given; default: the number of cores): the runs are independent, so the
results do not depend on N. Only the Python standard library is used. Every run's summary.json
stays in --work; a run already there is not repeated (an interrupted study resumes).

Which E and nu: summary.json names each definition (dem/measurement.hpp). The table compares the
paper's E (71 GPa) and nu (0.25) with the platen secant at 50% of the peak, strains from the start
of axial loading: the paper measures stress "by averaging the normal components of the contact
forces on both the bottom and top ends" and strain from the platens (Sec. 4.1, 3.2), identified "under
non-failure condition", where one stress / strain ratio from the start of loading is the natural
reading; the average (40-60%) and internal-gauge moduli are reported beside it.
"""
import concurrent.futures
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

PAPER = {  # Table 1 of the paper: its DEM results, and the laboratory values
    "E_GPa": {"dem": 71.0, "lab": 69.0},
    "nu": {"dem": 0.25, "lab": 0.26},
    "q_u_MPa": {"dem": 220.0, "lab": 216.0},
    "sigma_t_MPa": {"dem": 19.1, "lab": 9.3},  # lab: Brazilian; DEM: direct tension
    "phi_deg": {"dem": 58.0, "lab": 59.0},
    "c_MPa": {"dem": 32.6, "lab": 30.0},
}
ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
MICRO = ["--set", "contact.E_c_GPa=104.7", "--set", "contact.ks_kn=0.085", "--set", "contact.cohesion_MPa=429",
         "--set", "contact.friction_deg=68", "--set", "contact.tensile_MPa=34.2"]


def rockdem_binary():
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.join(here, "..", "..", "build", "bin", "rockdem")


def run(cmd, log):
    t0 = time.time()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        raise RuntimeError("failed: " + " ".join(cmd) + "\n" + proc.stderr[-2000:])
    log.write(" ".join(cmd) + f"  # {time.time() - t0:.1f} s\n")
    log.flush()


def run_all(jobs, n_workers):
    """Runs the (description, callable) jobs, n_workers at once; stops at the first failure."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, n_workers)) as pool:
        futures = {pool.submit(f): name for name, f in jobs}
        for fut in concurrent.futures.as_completed(futures):
            try:
                fut.result()
            except RuntimeError as e:
                for other in futures:
                    other.cancel()
                sys.exit(str(e))


def mohr_coulomb(points):
    """Least-squares sigma_1 = q + k sigma_3; phi = asin((k-1)/(k+1)), c = q (1 - sin phi) / (2 cos phi)."""
    n = len(points)
    mx = sum(p for p, _ in points) / n
    my = sum(s for _, s in points) / n
    sxx = sum((p - mx) ** 2 for p, _ in points)
    k = sum((p - mx) * (s - my) for p, s in points) / sxx
    q = my - k * mx
    phi = math.asin((k - 1) / (k + 1))
    c = q * (1 - math.sin(phi)) / (2 * math.cos(phi))
    return {"k": k, "q_MPa": q, "phi_deg": math.degrees(phi), "c_MPa": c}


MEASURED = os.path.join(ROOT, "data", "ldb_granite_martin1997")


def measured_curve(p):
    """The measured LdB curve at confinement p MPa (deviator against axial strain), or None."""
    path = os.path.join(MEASURED, f"p{int(p):02d}.csv")
    if not os.path.exists(path):
        return None
    rows = [line.strip().split(",") for line in open(path) if line.strip() and not line.startswith("#")]
    return [(float(e), float(q)) for e, q in rows[1:]]


def fig12_svg(curves, path, title):
    """Deviator against axial strain: the computed curves (solid) and the measured ones (dashed)."""
    colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"]
    w, h, left, bottom, right, top = 760, 460, 70, 50, 170, 40
    xs = [e for _, c, m in curves for e, _ in c + (m or [])]
    ys = [q for _, c, m in curves for _, q in c + (m or [])]
    xmax, ymax = max(xs) * 1.05, max(ys) * 1.08
    X = lambda e: left + (w - left - right) * e / xmax
    Y = lambda q: h - bottom - (h - top - bottom) * q / ymax
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<text x="{w / 2}" y="20" text-anchor="middle" font-size="14">{title}</text>',
           f'<line x1="{left}" y1="{h - bottom}" x2="{w - right}" y2="{h - bottom}" stroke="black"/>',
           f'<line x1="{left}" y1="{h - bottom}" x2="{left}" y2="{top}" stroke="black"/>',
           f'<text x="{(left + w - right) / 2}" y="{h - 12}" text-anchor="middle">axial strain (%, platens)</text>',
           f'<text x="18" y="{(h - bottom + top) / 2}" transform="rotate(-90 18 {(h - bottom + top) / 2})" '
           'text-anchor="middle">deviator sigma_1 - p (MPa)</text>']
    for i in range(6):
        e, q = xmax * i / 5, ymax * i / 5
        out.append(f'<text x="{X(e)}" y="{h - bottom + 16}" text-anchor="middle">{100 * e:.2f}</text>')
        out.append(f'<text x="{left - 6}" y="{Y(q) + 4}" text-anchor="end">{q:.0f}</text>')
    for k, (label, computed, measured) in enumerate(curves):
        colour = colours[k % len(colours)]
        pts = " ".join(f"{X(e):.1f},{Y(q):.1f}" for e, q in computed)
        out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1.5" points="{pts}"/>')
        if measured:
            pts = " ".join(f"{X(e):.1f},{Y(q):.1f}" for e, q in measured)
            out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1.5" stroke-dasharray="5,3" points="{pts}"/>')
        y0 = top + 18 * k
        out.append(f'<line x1="{w - right + 10}" y1="{y0}" x2="{w - right + 35}" y2="{y0}" stroke="{colour}" stroke-width="2"/>')
        out.append(f'<text x="{w - right + 40}" y="{y0 + 4}">{label}</text>')
    y0 = top + 18 * len(curves) + 10
    out.append(f'<text x="{w - right + 10}" y="{y0}">solid: computed</text>')
    out.append(f'<text x="{w - right + 10}" y="{y0 + 16}">dashed: measured</text>')
    out.append(f'<text x="{w - right + 10}" y="{y0 + 32}">(Martin 1997)</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def misfit_against_measured(per_seed, envelope_mean):
    """Eq. 9 of each packing's envelope and of their mean against the measured Lac du Bonnet peaks at
    the envelope's confinements (data/ldb_granite_martin1997, read as envelope_sweep.py reads a
    target), and the Eq. 9 the packing scatter alone is worth: sqrt(sum (sd / mean)^2). None when
    the dataset lacks a confinement of the envelope."""
    sys.path.insert(0, os.path.join(ROOT, "verification"))
    from envelope_sweep import eq9, read_target
    target = read_target(MEASURED)
    pressures = [p for p, _ in envelope_mean]
    if any(float(p) not in target for p in pressures):
        return None
    measured = [target[float(p)] for p in pressures]
    return {"dataset": os.path.relpath(MEASURED, ROOT), "pressures_MPa": pressures, "measured_sigma_1_MPa": measured,
            "per_packing": [eq9(measured, [dict(s["envelope"])[p] for p in pressures]) for s in per_seed],
            "mean_envelope": eq9(measured, [m for _, (m, _) in envelope_mean]),
            "packing_scatter": math.sqrt(sum((sd / m) ** 2 for _, (m, sd) in envelope_mean))}


def mean_sd(values):
    return (statistics.mean(values), statistics.stdev(values) if len(values) > 1 else 0.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--work", default="paper-work")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "..", "results"))
    ap.add_argument("--rockdem", default=rockdem_binary())
    ap.add_argument("--params", help="a rockdem input file with the micro parameters (default: the paper's)")
    ap.add_argument("--name", help="stem of the output tables with --params (default: the file's stem)")
    ap.add_argument("--packings", type=int, default=0, help="packings (seeds 1..N; default 5, --quick 2)")
    a = ap.parse_args()
    if a.params and not os.path.isfile(a.params):
        sys.exit(f"reproduce_paper.py: --params {a.params}: no such file")
    micro = [os.path.abspath(a.params)] if a.params else MICRO
    set_name = (a.name or os.path.splitext(os.path.basename(a.params))[0]) if a.params else None
    if a.packings < 0 or a.packings == 1:
        sys.exit(f"reproduce_paper.py: --packings {a.packings}: at least 2 (the scatter needs two)")
    seeds = list(range(1, (a.packings or (2 if a.quick else 5)) + 1))
    pressures = [10, 30] if a.quick else [4, 10, 15, 20, 30]
    n_threads = a.threads if a.threads > 0 else (1 if a.jobs > 1 else 0)
    threads = ["--threads", str(n_threads)] if n_threads > 0 else []
    os.makedirs(a.work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    log = open(os.path.join(a.work, "commands.log"), "a")
    t_start = time.time()
    tests = [("uniaxial", ["--set", "test.type=uniaxial"])]
    tests += [(f"triaxial_{p}", ["--set", "test.type=triaxial", "--set", f"test.confining_MPa={p}",
                                 "--set", "test.max_strain=0.03"]) for p in pressures]
    tests += [("tension", ["--set", "test.type=tension", "--set", "test.max_strain=0.002"])]

    def run_dir(seed, name):
        return os.path.join(a.work, f"seed{seed}", name if not set_name else f"{set_name}_{name}")

    def pack_job(seed):
        pack_dir = os.path.join(a.work, f"seed{seed}", "packing")
        return lambda: run([a.rockdem, "pack", "--set", f"specimen.seed={seed}", "--out", pack_dir] + threads, log)

    def test_job(seed, name, extra):
        pack = os.path.join(a.work, f"seed{seed}", "packing", "packing.csv")
        d = run_dir(seed, name)

        def job():
            run([a.rockdem, "run"] + micro + ["--set", "specimen.file=" + pack] + extra +
                ["--set", "output.vtk_frames=0", "--out", d] + threads, log)
            print(f"seed {seed} {name}: done ({time.time() - t_start:.0f} s)", file=sys.stderr)
        return job

    run_all([(f"pack {s}", pack_job(s)) for s in seeds
             if not os.path.exists(os.path.join(a.work, f"seed{s}", "packing", "packing.csv"))], a.jobs)
    run_all([(f"{s} {name}", test_job(s, name, extra)) for s in seeds for name, extra in tests
             if not os.path.exists(os.path.join(run_dir(s, name), "summary.json"))], a.jobs)
    rows = []
    for seed in seeds:
        result = {"seed": seed}
        for name, _ in tests:
            result[name] = json.load(open(os.path.join(run_dir(seed, name), "summary.json")))
        rows.append(result)

    per_seed = []
    for r in rows:
        u, t = r["uniaxial"], r["tension"]
        env = [(0.0, u["peak_axial_stress_MPa"])] + [(p, r[f"triaxial_{p}"]["peak_axial_stress_MPa"]) for p in pressures]
        mp, mg = u["moduli"]["platen"], u["moduli"]["gauge"]
        per_seed.append({
            "seed": r["seed"],
            # The table's E and nu: platen secant at 50% of the peak (see the module docstring).
            "E_GPa": mp["E_secant_50_GPa"], "nu": mp["nu_secant_50"],
            "E_platen_average_GPa": mp["E_average_GPa"], "E_platen_tangent_50_GPa": mp["E_tangent_50_GPa"],
            "E_gauge_average_GPa": mg["E_average_GPa"], "E_gauge_secant_50_GPa": mg["E_secant_50_GPa"],
            "nu_platen_average": mp["nu_average"], "nu_gauge_average": mg["nu_average"],
            "nu_gauge_secant_50": mg["nu_secant_50"], "seating_strain": mp["seating_strain"],
            "q_u_MPa": u["peak_axial_stress_MPa"], "strain_at_peak": u["strain_at_peak"],
            "crack_initiation_MPa": u["crack_initiation_stress_MPa"],
            "n_tensile_uniaxial": u["n_tensile_failures"], "n_shear_uniaxial": u["n_shear_failures"],
            "sigma_t_MPa": t["tensile_strength_MPa"], "envelope": env, "mohr_coulomb": mohr_coulomb(env),
            "porosity": u["packing"].get("porosity"),
            "wall_s": sum(r[k]["wall_s"] for k in r if k != "seed"),
        })
    summary = {}
    for key in ["E_GPa", "nu", "E_platen_average_GPa", "E_gauge_average_GPa", "nu_platen_average", "nu_gauge_average",
                "seating_strain", "q_u_MPa", "sigma_t_MPa"]:
        summary[key] = mean_sd([s[key] for s in per_seed])
    summary["phi_deg"] = mean_sd([s["mohr_coulomb"]["phi_deg"] for s in per_seed])
    summary["c_MPa"] = mean_sd([s["mohr_coulomb"]["c_MPa"] for s in per_seed])
    envelope_mean = [(p, mean_sd([dict(s["envelope"])[p] for s in per_seed])) for p, _ in per_seed[0]["envelope"]]
    against_ldb = misfit_against_measured(per_seed, envelope_mean)

    cmd = "verification/paper/reproduce_paper.py" + (" --quick" if a.quick else "") + \
        (f" --params {os.path.relpath(a.params)}" if a.params else "") + (f" --packings {a.packings}" if a.packings else "")
    report = {"command": cmd, "seeds": seeds, "confining_MPa": [0] + pressures, "per_seed": per_seed,
              "mean_sd": summary, "envelope_mean_sd": envelope_mean, "eq9_against_measured": against_ldb, "paper": PAPER,
              "wall_s": time.time() - t_start}
    stem = (set_name if set_name else "paper_reproduction") + ("_quick" if a.quick else "")
    with open(os.path.join(a.out, stem + ".json"), "w") as f:
        json.dump(report, f, indent=2)
    names = {"E_GPa": "E (GPa; platen secant at 50% of peak)", "nu": "nu (platen secant at 50% of peak)",
             "q_u_MPa": "q_u (MPa)", "sigma_t_MPa": "sigma_t (MPa)",
             "phi_deg": "phi (deg, envelope fit)", "c_MPa": "c (MPa, envelope fit)"}
    with open(os.path.join(a.out, stem + ".md"), "w") as f:
        f.write(f"# Reproduction of Wang & Tonon (2009), Table 1 and Fig 11\n\nMade by `{cmd}` "
                f"({len(seeds)} packings, seeds {seeds}; {report['wall_s'] / 60:.0f} min for this invocation, "
                "which reads a run found in --work instead of running it).\n"
                + (f"Micro parameters from `{os.path.relpath(a.params)}`; 2500 spheres in 16 x 32 mm. " if a.params else
                   "Micro parameters of the paper: E_c 104.7 GPa, K_s/K_n 0.085, c 429 MPa, phi 68 deg, T 34.2 MPa, "
                   "lambda 1.3, 2500 spheres in 16 x 32 mm. ") +
                "Rigid frictionless platens, membrane confinement, "
                "constant platen velocity (test.strain_rate_per_s default).\n\n"
                "E and nu are the platen secant at 50% of the peak (stress / strain from the start of axial loading, "
                "lateral from the boundary spheres' radial strain): the paper measures stress from the platen forces "
                "and strain from the platens under non-failure loading, and of the definitions below this one alone "
                "lands on the paper's 71 GPa with its micro parameters; Eq. 7 at them gives 69.1 GPa. That is the "
                "most likely reading of Table 1's E, not a proof; no one definition gives both the paper's E and "
                "its nu here (the secant nu counts the seating strain too; compare the table below).\n\n"
                f"The {len(seeds) * len(tests)} runs took {sum(s['wall_s'] for s in per_seed) / 60:.0f} min of "
                "rockdem wall time in total (see the per-run summary.json files in --work).\n\n")
        f.write("| property | this code, mean +- sd | paper DEM | laboratory |\n|---|---|---|---|\n")
        for k, label in names.items():
            m, sd = summary[k]
            f.write(f"| {label} | {m:.3g} +- {sd:.2g} | {PAPER[k]['dem']} | {PAPER[k]['lab']} |\n")
        f.write("\n## Which modulus (uniaxial test, mean +- sd over the packings)\n\n"
                "| definition | E (GPa) | nu |\n|---|---|---|\n")
        for label, ke, kn in [("platen, secant at 50% of the peak (the table's)", "E_GPa", "nu"),
                              ("platen, average over 40-60% of the peak", "E_platen_average_GPa", "nu_platen_average"),
                              ("internal gauge (central half), average over 40-60%", "E_gauge_average_GPa", "nu_gauge_average")]:
            (e, se), (n, sn) = summary[ke], summary[kn]
            f.write(f"| {label} | {e:.1f} +- {se:.1f} | {n:.3f} +- {sn:.3f} |\n")
        m, sd = summary["seating_strain"]
        f.write(f"\nSeating strain (axial-strain intercept of the platen average line): {m:.2e} +- {sd:.1e}.\n")
        f.write("\n## Strength envelope (Fig 11): peak sigma_1 (MPa) against confinement\n\n| p (MPa) | mean | sd | per packing |\n|---|---|---|---|\n")
        for p, (m, sd) in envelope_mean:
            vals = ", ".join(f"{dict(s['envelope'])[p]:.1f}" for s in per_seed)
            f.write(f"| {p:g} | {m:.1f} | {sd:.1f} | {vals} |\n")
        if against_ldb:
            f.write(f"\nEq. 9 against the measured peaks of `{against_ldb['dataset']}` (sigma_1 "
                    + " / ".join(f"{v:.1f}" for v in against_ldb["measured_sigma_1_MPa"]) + " MPa at "
                    + " / ".join(f"{p:g}" for p in against_ldb["pressures_MPa"]) + " MPa): per packing "
                    + " / ".join(f"{v:.3f}" for v in against_ldb["per_packing"])
                    + f", the mean envelope {against_ldb['mean_envelope']:.3f}. What the packing scatter alone is "
                    f"worth (root sum of squares of sd / mean over the points): {against_ldb['packing_scatter']:.3f}.\n")
        f.write("\n## Per packing\n\n| seed | E secant 50% (GPa) | E average 40-60% (GPa) | nu secant 50% | q_u (MPa) | strain at peak | crack init. (MPa) | tensile / shear failures (uniaxial) | sigma_t (MPa) | phi (deg) | c (MPa) |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
        for s in per_seed:
            mc = s["mohr_coulomb"]
            f.write(f"| {s['seed']} | {s['E_GPa']:.1f} | {s['E_platen_average_GPa']:.1f} | {s['nu']:.3f} | {s['q_u_MPa']:.1f} | "
                    f"{s['strain_at_peak']:.2e} | {s['crack_initiation_MPa']:.1f} | {s['n_tensile_uniaxial']} / {s['n_shear_uniaxial']} | "
                    f"{s['sigma_t_MPa']:.1f} | {mc['phi_deg']:.1f} | {mc['c_MPa']:.1f} |\n")
    # Fig 12 and Fig 16: curves and crack counts of the first packing, for plotting.
    first = seeds[0]
    curves = os.path.join(a.out, stem + "_curves_seed%d.csv" % first)
    with open(curves, "w") as f:
        f.write("test,axial_strain,deviator_MPa,lateral_strain,gauge_axial_strain,gauge_lateral_strain,"
                "n_tensile_failures,n_shear_failures\n")
        for name in ["uniaxial"] + [f"triaxial_{p}" for p in pressures]:
            hist = os.path.join(run_dir(first, name), "history.csv")
            n_rows = 0
            with open(hist) as h:
                head = h.readline().strip().split(",")
                ix = {k: i for i, k in enumerate(head)}
                for line in h:
                    v = line.strip().split(",")
                    if v[ix["stage"]] != "axial":
                        continue
                    dev = 0.5 * (float(v[ix["axial_stress_top_MPa"]]) + float(v[ix["axial_stress_bottom_MPa"]])) - float(v[ix["confining_MPa"]])
                    f.write(f"{name},{v[ix['axial_strain']]},{dev:.4f},{v[ix['lateral_strain']]},"
                            f"{v[ix['gauge_axial_strain']]},{v[ix['gauge_lateral_strain']]},"
                            f"{v[ix['n_tensile_failures']]},{v[ix['n_shear_failures']]}\n")
                    n_rows += 1
            if n_rows < 10:  # an empty curve is a broken study, not a result
                os.remove(curves)
                sys.exit(f"{hist}: {n_rows} axial-loading rows; the curves file was not written")
    # Fig 12 against the measured curves at the same confinements (packing 1; strains from the
    # start of axial loading for both, the measured ones from the specimen ends).
    by_test = {}
    for line in open(curves).readlines()[1:]:
        v = line.split(",")
        by_test.setdefault(v[0], []).append((float(v[1]), float(v[2])))
    fig = [(f"p = {p:g} MPa", by_test["uniaxial" if p == 0 else f"triaxial_{p}"], measured_curve(p))
           for p in [0] + pressures]
    fig12_svg(fig, os.path.join(a.out, stem + "_fig12.svg"),
              f"Fig. 12: stress-strain curves, packing {first} ({os.path.basename(a.params) if a.params else 'paper parameters'})")
    with open(os.path.join(a.out, stem + ".md"), "a") as f:
        f.write(f"\n## Fig 12 against the measured curves\n\n![Fig 12]({stem}_fig12.svg)\n")
    print(open(os.path.join(a.out, stem + ".md")).read())


if __name__ == "__main__":
    main()
