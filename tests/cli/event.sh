#!/usr/bin/env bash
# A historical case (cases/<event>) end to end, as its README tells a user: `frana prepare`,
# `frana run`, `frana post` at one resolution, then:
# - every command exits 0 and the run completes;
# - the volume balance of every material (kept volume at the end + what flowed off the area,
#   against the start: summary.json volume_balance) is within 3 % (without a FIGURES file: a
#   quick run's volumes are among its figures, with the tolerances of its README);
# - the released material moved downslope: the centroid probe's elevation fell by more than
#   h / 10, the particles' initial jitter (docs/gis.md), so that noise cannot pass for motion;
# - every output file opens and reads whole (open_outputs.py);
# - with a FIGURES file (the nightly run of the quick resolution), the figures of the case's
#   README (expected.toml) hold within their stated tolerances (check_figures.py).
# Usage: event.sh FRANA CASE_TOML WORK_DIR RESOLUTION CENTROID_PROBE [FIGURES_TOML]
set -u
frana=$1 case_toml=$2 work=$3 resolution=$4 centroid=$5 figures=${6:-}
here=$(dirname "$0")
. "$here/checks.sh"
rm -rf "$work" && mkdir -p "$work"
out="$work/out"

"$frana" prepare "$case_toml" -o "$out" --resolution "$resolution" > "$work/prepare.log" 2>&1
code=$?
check "prepare exits 0" [ $code -eq 0 ]
[ $code -eq 0 ] || cat "$work/prepare.log"
for f in initial.vtu case.h5 prepare.json; do check "prepare wrote $f" [ -s "$out/$f" ]; done

start=$(date +%s)
"$frana" run "$case_toml" -o "$out" --resolution "$resolution" --threads 2 --quiet \
  > "$work/run.log" 2>&1
code=$?
echo "run: $(($(date +%s) - start)) s"
check "run exits 0" [ $code -eq 0 ]
[ $code -eq 0 ] || tail -5 "$work/run.log"
check "run completed" grep -q '"status": "completed"' "$out/summary.json"

"$frana" post "$out" > "$work/post.log" 2>&1
code=$?
check "post exits 0" [ $code -eq 0 ]
[ $code -eq 0 ] || cat "$work/post.log"
for f in metrics.json report.md overview.png terrain.tif deposit_thickness.tif; do
  check "post wrote $f" [ -s "$out/post/$f" ]
done

# volumes and motion from summary.json and probes.csv
python3 - "$out" "$centroid" "$figures" > "$work/physics.log" <<'PY'
import csv, json, sys
out, centroid, figures = sys.argv[1], sys.argv[2], sys.argv[3]
s = json.load(open(f"{out}/summary.json"))
p = json.load(open(f"{out}/prepare.json"))
h = p["spacing"]
ok = True
for name, change in s["volume_balance"].items():
    # the 3 % bound at smoke; a quick run's volumes are among its expected figures
    good = abs(change) <= 0.03 or bool(figures)
    ok &= good
    print(f"volume {name}: {s['volume_start'][name]:.6g} -> {s['volume_end'][name]:.6g} m3,"
          f" outflow {s['outflow'][name]:.6g} m3 ({100 * change:+.2f} %, bound 3 %)"
          f"{'' if good else ' FAIL'}")
rows = list(csv.DictReader(open(f"{out}/probes.csv")))
z0, z1 = float(rows[0][centroid + ".z"]), float(rows[-1][centroid + ".z"])
good = z0 - z1 > 0.1 * h
ok &= good
print(f"centroid z: {z0:.2f} -> {z1:.2f} m (drop {z0 - z1:.2f} m, at least h/10 = {0.1 * h:g} m)"
      f"{'' if good else ' FAIL'}")
sys.exit(0 if ok else 1)
PY
code=$?
cat "$work/physics.log"
check "volumes within 3 % and material moved downslope" [ $code -eq 0 ]

python3 "$here/open_outputs.py" "$out" > "$work/open.log" 2>&1
code=$?
tail -20 "$work/open.log"
check "every output opens" [ $code -eq 0 ]

if [ -n "$figures" ]; then
  python3 "$here/check_figures.py" "$out" "$figures"
  check "the README's figures hold" [ $? -eq 0 ]
fi
checks_done
