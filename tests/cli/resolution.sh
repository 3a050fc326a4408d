#!/usr/bin/env bash
# [resolution] and --resolution: `frana info` prints the chosen resolution and its spacing (the
# default without the flag); an unknown name exits 1 with one line naming the flag, the name and
# the valid names; `frana prepare` and `frana run` record the resolution (prepare.json, the first
# line of the run, summary.json); a checkpoint of one resolution does not continue another.
# Usage: resolution.sh FRANA_EXECUTABLE SOURCE_DIR OUT_DIR
set -u
frana=$1 source=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
source "$(dirname "${BASH_SOURCE[0]}")/checks.sh"
one_line() { [ "$(grep -c . "$1")" -eq 1 ]; }

# The restart test's small dam break at two resolutions.
case_file=$out/case.toml
{
  cat "$source/tests/cli/data/restart_case.toml"
  printf '[resolution]\ndefault = "quick"\n'
  printf 'paper = {spacing = 0.005, dt = 1e-3}\n'
  printf 'quick = {spacing = 0.01, dt = 2e-3, end = 0.004}\n'
} > "$case_file"

"$frana" info "$case_file" --resolution paper --threads 2 > "$out/info_paper.log" 2>&1
check "info --resolution paper exits 0" [ $? -eq 0 ]
check "info names the chosen resolution" grep -qF 'resolution paper (of paper, quick)' "$out/info_paper.log"
check "info prints the chosen spacing" grep -qF 'spacing h = 0.005 m' "$out/info_paper.log"

"$frana" info "$case_file" --threads 2 > "$out/info_default.log" 2>&1
check "info without the flag exits 0" [ $? -eq 0 ]
check "info without the flag takes the default" grep -qF 'resolution quick (of paper, quick)' "$out/info_default.log"
check "info prints the default's spacing" grep -qF 'spacing h = 0.01 m' "$out/info_default.log"

"$frana" info "$case_file" --resolution fine > "$out/unknown.stdout" 2> "$out/unknown.stderr"
check "an unknown resolution exits 1" [ $? -eq 1 ]
check "an unknown resolution: one line on stderr" one_line "$out/unknown.stderr"
check "an unknown resolution: nothing on stdout" [ ! -s "$out/unknown.stdout" ]
for w in "$case_file" "--resolution" '"fine"' "paper, quick"; do
  check "an unknown resolution: stderr names $w" grep -qF -- "$w" "$out/unknown.stderr"
done

"$frana" prepare "$case_file" -o "$out/prepared" --resolution paper --threads 2 > "$out/prepare.log" 2>&1
check "prepare --resolution paper exits 0" [ $? -eq 0 ]
check "prepare.json has the resolution" grep -q '"resolution": "paper"' "$out/prepared/prepare.json"
check "prepare.json has its spacing" grep -q '"spacing": 0.005' "$out/prepared/prepare.json"

"$frana" run "$case_file" -o "$out/quick" --threads 2 --quiet > "$out/run.log" 2>&1
check "run exits 0" [ $? -eq 0 ]
check "the run says its resolution first" grep -q '^restart_dambreak: resolution quick (of paper, quick): spacing h = 0.01 m, dt = 0.002 s' <(head -1 "$out/run.log")
check "summary.json has the resolution" grep -q '"resolution": "quick"' "$out/quick/summary.json"
check "the resolution's end time is used" grep -q '"end_time": 0.004' "$out/quick/summary.json"

"$frana" run "$case_file" -o "$out/quick" --resolution paper --restart --threads 2 --quiet \
  > "$out/restart.stdout" 2> "$out/restart.stderr"
check "a restart at another resolution exits 1" [ $? -eq 1 ]
check "a restart at another resolution: one line" one_line "$out/restart.stderr"
check "a restart at another resolution names both" \
  grep -qF 'written at resolution "quick", but this run asks for "paper"' "$out/restart.stderr"
"$frana" run "$case_file" -o "$out/quick" --resolution quick --restart --threads 2 --quiet \
  > "$out/restart_same.log" 2>&1
check "a restart at the same resolution exits 0" [ $? -eq 0 ]

checks_done
