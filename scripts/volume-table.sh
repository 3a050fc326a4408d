#!/usr/bin/env bash
# The volume ledger (docs/solver.md, "The volume ledger") of the cases the volume figures are
# measured on: runs each and prints one markdown row per material from its summary.json.
# Usage: scripts/volume-table.sh FRANA OUT_DIR [--without-controls] [--numerics 'KEY = VALUE']...
#                                [--threads N] [CASE ...]
#   CASE: dambreak chute45 chute45_paper gravel sand slope40 slope60 reservoir impulse vajont
#         frank cougar (default: all but chute45_paper)
#   --without-controls   run each case with volume_control = false and volume_relaxation = 0
#   --numerics 'K = V'   add the line to each case's [numerics] (a key the case does not set)
#   (both run a copy of the case file beside it, removed afterwards)
set -euo pipefail
usage() { echo "usage: scripts/volume-table.sh FRANA OUT_DIR [--without-controls] [--numerics 'KEY = VALUE']... [--threads N] [CASE ...]" >&2; exit 2; }
[ $# -ge 2 ] || usage
frana=$(realpath "$1") out=$(realpath -m "$2")
shift 2
controls=keep threads=2 cases=() extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --without-controls) controls=off ;;
    --threads) threads=$2; shift ;;
    --numerics) extra+=("$2"); shift ;;
    -*) usage ;;
    *) cases+=("$1") ;;
  esac
  shift
done
[ ${#cases[@]} -gt 0 ] ||
  cases=(dambreak chute45 gravel sand slope40 slope60 reservoir impulse vajont frank cougar)
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"

# case -> "file resolution end-time(or -) gis(yes/no)"
spec() {
  case $1 in
    dambreak) echo "lab/dambreak/case.toml L25 0.7 no" ;;      # T = t sqrt(2 g / L) = 8
    chute45) echo "lab/chute45/case.toml quick - no" ;;
    chute45_paper) echo "lab/chute45/case.toml paper - no" ;;
    gravel) echo "lab/chute_two_plane/gravel.toml quick - no" ;;
    sand) echo "lab/chute_two_plane/sand.toml quick - no" ;;
    slope40) echo "lab/erodible/slope40.toml quick - no" ;;
    slope60) echo "lab/erodible/slope60.toml quick - no" ;;
    reservoir) echo "lab/reservoir_slide/case.toml quick - no" ;;
    impulse) echo "lab/impulse_wave/case.toml quick - no" ;;
    vajont) echo "vajont/case.toml quick - yes" ;;
    frank) echo "frank/case.toml quick - yes" ;;
    cougar) echo "cougar/case.toml quick - yes" ;;
    *) echo "volume-table: unknown case '$1' (valid: dambreak chute45 chute45_paper gravel sand slope40 slope60 reservoir impulse vajont frank cougar)" >&2; exit 2 ;;
  esac
}

echo "| case | material | kept | flying | outflow | change | solver | remesh | added | removed | wall s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  read -r file resolution end gis <<< "$(spec "$c")"
  toml=$root/cases/$file
  variant=
  if [ $controls = off ] || [ ${#extra[@]} -gt 0 ]; then
    variant=${toml%.toml}.$$.variant.toml
    cp "$toml" "$variant"
    trap 'rm -f "$variant"' EXIT
    if [ $controls = off ]; then
      sed -i -E -e 's/^volume_control *=.*/volume_control = false/' \
                -e 's/^volume_relaxation *=.*/volume_relaxation = 0/' "$variant"
    fi
    for line in "${extra[@]}"; do
      sed -i "/^\[numerics\]/a $line" "$variant"
    done
    toml=$variant
  fi
  run_out=$out/$c
  args=(--resolution "$resolution")
  [ "$end" = - ] || args+=(--end-time "$end")
  if [ "$gis" = yes ]; then
    "$frana" prepare "$toml" -o "$run_out" --resolution "$resolution" > "$out/$c.prepare.log" 2>&1
  fi
  start=$(date +%s)
  status=0
  "$frana" run "$toml" "${args[@]}" -o "$run_out" --threads "$threads" --quiet > "$out/$c.log" 2>&1 || status=$?
  wall=$(($(date +%s) - start))
  [ -n "$variant" ] && rm -f "$variant"
  if [ ! -f "$run_out/summary.json" ]; then
    echo "| $c | (no summary.json: exit $status, see $out/$c.log) | | | | | | | | | $wall |"
    continue
  fi
  python3 - "$run_out/summary.json" "$c" "$wall" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
pct = lambda x, v0: f"{100 * x / v0:+.1f} %" if v0 else "-"
for name, l in s["volume_ledger"].items():
    v0 = l["start"]
    print(f"| {sys.argv[2]}{'' if s['status'] == 'completed' else ' (' + s['status'] + ')'} | {name} "
          f"| {pct(l['kept'] - v0, v0)} | {pct(l['flying'], v0)} | {pct(l['outflow'], v0)} "
          f"| {pct(l['kept'] + l['flying'] + l['outflow'] - v0, v0)} | {pct(l['solver'], v0)} "
          f"| {pct(l['remesh'], v0)} | {l['added']} | {l['removed']} | {sys.argv[3]} |")
PY
done
