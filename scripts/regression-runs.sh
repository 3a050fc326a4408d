#!/usr/bin/env bash
# Runs the cases whose outputs a change that must not alter results is checked against:
# the dam break (to T = 3, t = 0.26 s), the 45 degree chute (quick), the impulse wave (quick, to 0.5 s) and the
# Vajont (smoke), each on 2 threads. Compare two such folders with scripts/compare-runs.py.
# Usage: scripts/regression-runs.sh FRANA OUT_DIR [CASE ...]   (CASE: dambreak chute45 impulse vajont)
set -euo pipefail
frana=$(realpath "$1") out=$2
shift 2
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(dambreak chute45 impulse vajont)
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
for c in "${cases[@]}"; do
  case $c in
    dambreak) args=("$root/cases/lab/dambreak/case.toml" --end-time 0.26) ;;
    chute45) args=("$root/cases/lab/chute45/case.toml" --resolution quick --end-time 0.8) ;;
    impulse) args=("$root/cases/lab/impulse_wave/case.toml" --resolution quick --end-time 0.5) ;;
    vajont)
      "$frana" prepare "$root/cases/vajont/case.toml" -o "$out/vajont" --resolution smoke \
        > "$out/vajont.prepare.log" 2>&1
      args=("$root/cases/vajont/case.toml" --resolution smoke) ;;
    *) echo "regression-runs: unknown case '$c' (valid: dambreak chute45 impulse vajont)" >&2; exit 1 ;;
  esac
  start=$(date +%s)
  "$frana" run "${args[@]}" -o "$out/$c" --threads 2 --quiet > "$out/$c.log" 2>&1
  echo "$c: $(($(date +%s) - start)) s"
done
