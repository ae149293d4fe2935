#!/usr/bin/env python3
"""Reads a measured-loop history (verify --suite measured: DIR/history.jsonl) and prints, for each run,
the unconfined test's gauge E as stored and as the moduli window reads it since commit 161af69
(dem/src/measurement.cpp, fit_window: a crack burst below the 40-60% window leaves the window to the
reloading branch; before, to the two curve points around its centre). The rule is restated here to
audit histories written before the fix; the C++ is the definition.

    scripts/audit-gauge-window.py HISTORY.jsonl [...]
"""
import json
import sys


def fit_window(stress, strain, peak_i, peak, lo, hi, reloading_branch):
    ea, sa, start = [], [], 0
    while start <= peak_i and len(ea) < 2:
        ea, sa, running_max, i, burst = [], [], 0.0, start, False
        while i <= peak_i:
            f = stress[i] / peak
            if f > hi:
                break
            if stress[i] < running_max - 0.02 * peak:
                burst = True
                break
            running_max = max(running_max, stress[i])
            if f >= lo:
                ea.append(strain[i])
                sa.append(stress[i])
            i += 1
        if not burst or not reloading_branch:
            break
        start = max(i, start + 1)
    if len(ea) < 2:
        ea, sa = [], []
        for i in range(1, peak_i + 1):
            if stress[i] >= 0.5 * (lo + hi) * peak:
                ea, sa = [strain[i - 1], strain[i]], [stress[i - 1], stress[i]]
                break
    if len(ea) < 2:
        return float("nan")
    mx, my = sum(ea) / len(ea), sum(sa) / len(sa)
    sxx = sum((x - mx) ** 2 for x in ea)
    return sum((x - mx) * (y - my) for x, y in zip(ea, sa)) / sxx if sxx > 0 else 0.0


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for path in sys.argv[1:]:
        runs = changed = 0
        for line in open(path):
            rec = json.loads(line).get("value", {})
            if "points" not in rec:
                continue
            p = rec["points"][0]  # the scored tests by confinement: the first is the unconfined one
            s, g = p["curve_sigma_1_Pa"], p["curve_gauge_strain"]
            peak_i = max(range(len(s)), key=lambda i: s[i])
            old = fit_window(s, g, peak_i, s[peak_i], 0.4, 0.6, False)
            new = fit_window(s, g, peak_i, s[peak_i], 0.4, 0.6, True)
            runs += 1
            changed += abs(old - new) > 1e-6 * abs(new)
            print(f"{rec.get('label', '')[:60]:60s} stored {p['E_gauge_Pa'] / 1e9:8.1f}  two-point rule {old / 1e9:8.1f}"
                  f"  window {new / 1e9:8.1f} GPa")
        print(f"{path}: {runs} runs, {changed} read differently")


if __name__ == "__main__":
    main()
