#!/bin/bash
# The measured-data loop tested blind (issue 13): for each effect of the catalogue, a dataset with no
# effect, and two distortions outside the catalogue, make-dataset writes an anonymous dataset
# (caseNN: nothing in it names what made it; the key goes to OUT/keys/), the loop runs on it
# (verify --suite measured --quick), and OUT/summary.md sets each verdict beside its key.
#   scripts/blind-study.sh OUT [BIN_DIR] [CASE ...]   (BIN_DIR: where verify and make-dataset are,
#                                                     build/bin; CASE: run only these, e.g. case11)
# The planted values are not the loop's probe values (calibration/effect_candidates.cpp). Cases 11-13
# plant three of the effects at 1.5-2.4 times the strength of 03, 05 and 07: an error cut is bounded by
# the error before over the floor a right model leaves (the report's "floor"), and at the weaker
# strengths that bound is near 3x. Case 14 plants machine compliance at 1.5: case02's 0.5 was
# 2.8 until stop 28 (the ratio was read against the quick specimen's seating modulus, 14.7 against
# 82.8 GPa) and is a weak compliance now. Case 15 plants crack_closure (microcracks whose gaps close
# over the first 1e-3 of strain, stop 32) at 0.3, beside case03's microcracks 0.3 (gaps 1e-4).
# Case 16 makes the data at K_s/K_n 0.3 against the loop's 0.085 (stop 41): a base parameter mis-set,
# outside the catalogue (BLIND_LOOP_FLAGS=--fit-ks-kn lets the loop fit it); the packing stage runs
# the contact law, so its data come from another packing than the loop's. Case 17 mis-sets the same
# on the loop's own packing (make-dataset --test-set, stop 42).
# ~6 min a case on 2 cores (the 300-sphere specimen). BLIND_LOOP_FLAGS, when set, is passed to the
# loop (e.g. BLIND_LOOP_FLAGS="--realizations bond-order").
set -euo pipefail
loop_flags=${BLIND_LOOP_FLAGS:-}
out=${1:?usage: scripts/blind-study.sh OUT [BIN_DIR]}
bin=${2:-$(dirname "$0")/../build/bin}
only=("${@:3}")
mkdir -p "$out/data" "$out/keys" "$out/loops"
cases=(
  "none|"
  "machine_compliance|--effect machine_compliance=0.5"
  "microcracks|--effect microcracks=0.3"
  "bond_strength|--effect bond_strength=0.5"
  "end_non_flatness|--effect end_non_flatness=0.001"
  "end_friction|--effect end_friction=0.5"
  "bond_moments|--effect bond_moments=0.5"
  "load_cell_offset|--load-cell-offset-MPa 8"
  "confining_mislabelled|--confining-label-factor 1.2"
  "rolling_resistance|--effect rolling_resistance=0.3"
  "microcracks|--effect microcracks=0.45"
  "end_non_flatness|--effect end_non_flatness=0.0016"
  "bond_moments|--effect bond_moments=1.2"
  "machine_compliance|--effect machine_compliance=1.5"
  "crack_closure|--effect crack_closure=0.3"
  "ks_kn_mis_set|--set contact.ks_kn=0.3"
  "ks_kn_mis_set_same_packing|--test-set contact.ks_kn=0.3"
)
echo "| case | planted | verdict | effect found | value | sd | error before -> after (%) | floor before, after (%) | largest cut (before / floor) | wall (s, summed over the runs) |" > "$out/summary.md"
echo "|---|---|---|---|---|---|---|---|---|---|" >> "$out/summary.md"
n=0
for c in "${cases[@]}"; do
  n=$((n + 1))
  id=$(printf "case%02d" $n)
  planted=${c%%|*}
  args=${c#*|}
  if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " == *" $id "* ]]; then continue; fi
  # A case that fails is reported as failed with its log's last line; the others still run.
  if ! { [ -f "$out/data/$id/dataset.yaml" ] || "$bin/make-dataset" --quick --out "$out/data/$id" --key "$out/keys/$id.json" \
           $args > "$out/keys/$id.log" 2>&1; }; then
    echo "| $id | $planted $args | make-dataset failed: $(tail -1 "$out/keys/$id.log") | | | | | | | |" >> "$out/summary.md"
    continue
  fi
  resume=""
  [ -f "$out/loops/$id/history.jsonl" ] && resume="--resume"
  if ! { [ -f "$out/loops/$id/report.json" ] || "$bin/verify" --suite measured --quick --data "$out/data/$id" \
           --out "$out/loops/$id" $resume $loop_flags > "$out/loops/$id.log" 2>&1; }; then
    echo "| $id | $planted $args | loop failed: $(tail -1 "$out/loops/$id.log") | | | | | | | |" >> "$out/summary.md"
    continue
  fi
  python3 - "$out/loops/$id/report.json" "$id" "$planted $args" >> "$out/summary.md" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
after = r["error_after_rms_percent"]
val = "-" if r["value"] is None else "%.4g" % r["value"]
sd = "-" if r["sigma"] is None else "%.2g" % r["sigma"]
err = "%.3g" % r["error_before_rms_percent"] + (" -> %.3g" % after if after is not None else "")
fb, fa = r["error_floor_before_rms_percent"], r["error_floor_after_rms_percent"]
floor = "%.3g" % fb + (", %.3g" % fa if fa is not None else "")
bound = "%.2g" % (r["error_before_rms_percent"] / fb)
print(f"| {sys.argv[2]} | {sys.argv[3]} | {r['verdict']} | {r['effect'] or '-'} | {val} | {sd} | {err} | {floor} | {bound} | {r.get('run_wall_s', r['wall_s']):.0f} |")
PY
  tail -1 "$out/summary.md"
done
