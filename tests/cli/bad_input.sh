#!/usr/bin/env bash
# Bad input to the frana executable: each case must exit 1 with exactly one line on stderr
# that names the case file and the offending key, and leave no output file behind.
# Usage: bad_input.sh FRANA_EXECUTABLE WORK_DIR
set -u
frana=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
failures=0
cases=0
sanitized=${ASAN_OPTIONS:+yes} # `make asan` sets ASAN_OPTIONS

good_case() {
  cat <<'TOML'
[case]
name = "t"
[numerics]
spacing = 0.1
[[material]]
name = "water"
model = "newtonian"
density = 1000
viscosity = 1e-3
[[block]]
material = "water"
box = [[0, 0, 0], [1, 1, 1]]
TOML
}

# check NAME EXPECTED_WORDS SED_EXPRESSION_OR_EXTRA_TEXT
check() {
  local name=$1 words=$2 file="$work/$1.toml" out="$work/out_$1"
  # Every case runs under an address-space limit (8 GiB unless the case sets one), so that a
  # guard that fails shows as a failed check, not as a machine out of memory; not under the
  # sanitizers, whose shadow memory takes terabytes of address space.
  (if [ -z "$sanitized" ]; then ulimit -v "${limit_address_space:-8388608}"; fi
   exec "$frana" prepare "$file" -o "$out") >"$work/$name.stdout" 2>"$work/$name.stderr"
  local code=$? lines problems=()
  lines=$(wc -l <"$work/$name.stderr")
  [ $code -eq 1 ] || problems+=("exit code $code, expected 1")
  [ "$lines" -eq 1 ] || problems+=("$lines lines on stderr, expected 1")
  for w in "$file" $words; do
    grep -qF -- "$w" "$work/$name.stderr" || problems+=("stderr lacks '$w'")
  done
  if [ -e "$out" ] && [ -n "$(ls -A "$out")" ]; then problems+=("left files in $out"); fi
  cases=$((cases+1))
  if [ ${#problems[@]} -eq 0 ]; then
    echo "ok   $name: $(cat "$work/$name.stderr")"
  else
    echo "FAIL $name: ${problems[*]}: $(cat "$work/$name.stderr")"
    failures=$((failures+1))
  fi
}

good_case | sed 's/spacing = 0.1/spacing = -0.1/' >"$work/negative_spacing.toml"
check negative_spacing "numerics.spacing"
good_case | sed 's/spacing = 0.1/spacing = 0.1\nspaceing = 0.2/' >"$work/unknown_key.toml"
check unknown_key "numerics.spaceing unknown"
good_case | sed 's/box = \[\[0, 0, 0\]/box = [[nan, 0, 0]/' >"$work/nan_coordinate.toml"
check nan_coordinate "block[1].box"
good_case | sed 's/\[1, 1, 1\]\]/[1, 1, 0]]/' >"$work/coplanar_block.toml"
check coplanar_block "block[1]"
{ good_case; printf '[[wall]]\nbox = [[2, 2, 2], [3, 3, 3]]\n'; } >"$work/no_particles.toml"
check no_particles "block[1] no particle"
good_case | sed 's/^box = .*/layer = {plane = {point = [0, 0, 0], normal = [0, 0, 1]}, extent = [[0, 0], [1, 1]], thickness = 0.04}/' >"$work/thin_layer.toml"
check thin_layer "block[1].layer.thickness 0.04"
good_case | sed 's/^box = .*/layer = {plane = {point = [0, 0, 0], normal = [0, 0, 1]}, extent = [[0, 0], [1, 1]], thick = 0.5}/' >"$work/layer_key.toml"
check layer_key "block[1].layer.thick"
good_case | sed 's/density = 1000/density = "heavy"/' >"$work/wrong_type.toml"
check wrong_type "material[1].density"
{ good_case; printf '[[probe]]\nname = "front"\nkind = "front"\nmaterial = "sand"\n'; } >"$work/probe_material.toml"
check probe_material "probe[1].material sand"
# The memory guard (core/memory_budget.hpp): 10^12 particles are refused before any is made,
# whatever the machine; 1.2 million fit this machine but not a 1 GiB address space.
good_case | sed 's/spacing = 0.1/spacing = 1e-5/; s/\[1, 1, 1\]\]/[0.1, 0.1, 0.1]]/' >"$work/too_many_particles.toml"
check too_many_particles "numerics.spacing 1e+12 nodes at least"
good_case | sed 's/spacing = 0.1/spacing = 0.01/' >"$work/beyond_ulimit.toml"
if [ -z "$sanitized" ]; then
  limit_address_space=1048576 check beyond_ulimit "numerics.spacing ulimit -v at least"
fi
printf '[case\nname = "t"\n' >"$work/syntax.toml"
check syntax "invalid TOML"
check missing_file "cannot read"

echo "$((cases - failures)) passed, $failures failed"
[ $failures -eq 0 ]
