#!/usr/bin/env bash
# `frana run`: a short run writes every output of docs/design.md section 7 and nothing half-written; a run
# that diverges exits 2 with one line, keeps its outputs and says so in summary.json; an
# unknown solver is one line and writes nothing.
# Usage: run.sh FRANA_EXECUTABLE SOURCE_DIR OUT_DIR
set -u
frana=$1 source=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
source "$(dirname "${BASH_SOURCE[0]}")/checks.sh"

# A short Couette run.
"$frana" run "$source/cases/lab/couette/case.toml" -o "$out/couette" --end-time 0.02 \
  --threads 2 --quiet > "$out/couette.log" 2>&1
check "couette run exits 0" [ $? -eq 0 ]
for f in results.pvd probes.csv steps.csv summary.json vtk/step_00000.vtu vtk/step_00010.vtu; do
  check "couette writes $f" [ -s "$out/couette/$f" ]
done
check "no .part or temporary file left" \
  [ "$(find "$out/couette" -name '*.part' -o -name '.*.tmp.*' | wc -l)" -eq 0 ]
check "probes.csv header" grep -qx 'time,V,F_lid.x,F_lid.y,F_lid.z' <(head -1 "$out/couette/probes.csv")
check "probes.csv one row per step plus t = 0" [ "$(wc -l < "$out/couette/probes.csv")" -eq 12 ]
for key in case version status end_time steps nodes_max wall_seconds us_per_node_step memory \
           peak_resident_bytes bytes_per_node timings \
           volume_start volume_end probes warnings; do
  check "summary.json has $key" grep -q "\"$key\"" "$out/couette/summary.json"
done
check "status completed" grep -q '"status": "completed"' "$out/couette/summary.json"

# A time step far too large for the flow: diverges at the first step. With the strong free-surface
# rows its pressure solves fail, which is what the retries below are checked on (with the weak
# condition they converge, and the run stops on the flow's speed).
cat > "$out/diverging.toml" <<'TOML'
gravity = [0.0, 0.0, -9.81]
[case]
name = "diverging"
[time]
end = 2
dt = 0.05
dt_max = 0.05
[output]
every = 0.1
[numerics]
spacing = 0.01
free_surface = "strong"
[[material]]
name = "water"
model = "newtonian"
density = 1000
viscosity = 1e-3
[[block]]
material = "water"
box = [[0.0, 0.0, 0.0], [0.05, 0.03, 0.1]]
lattice = "jittered"
[[wall]]
box = [[0.0, 0.0, 0.0], [0.3, 0.03, 0.2]]
open_top = true
TOML
"$frana" run "$out/diverging.toml" -o "$out/diverging" --quiet > "$out/diverging.log" 2>&1
status=$?
check "diverging run exits 2" [ $status -eq 2 ]
check "one line on stderr naming the step, the time and the worst node" \
  grep -Eq "diverged at step [0-9]+, t = [0-9.e-]+ s: .*node [0-9]+ \(water\) at \(" "$out/diverging.log"
check "summary says diverged" grep -q '"status": "diverged"' "$out/diverging/summary.json"
# Its pressure solves fail within a few steps: each failed step is taken again at dt/2, dt/4,
# dt/8 (time.retries = 3), each retry a warning (at most 20 warnings in all), before the flow's
# speed, a last failed solve or its particles piled up in a corner stop the run. Which step
# fails first depends on round-off (2 threads, or a sanitizer build).
retries=$(grep -o '"retries": [0-9]*' "$out/diverging/summary.json" | grep -o '[0-9]*$')
warned=$(grep -c 'taken again at dt' "$out/diverging/summary.json")
# Under the sanitizers' round-off the particles may pile up (step 2) before any solve fails:
# then there is nothing to retry, and no warning may claim a retry.
if [ "${retries:-0}" -eq 0 ] && grep -q "coincide" "$out/diverging.log"; then
  check "no retry, no retry warning, when particles met before any solve failed" [ "$warned" -eq 0 ]
else
  check "failed solves retried" [ "${retries:-0}" -ge 1 ]
  check "each retry a warning" [ "$warned" -ge 1 -a "$warned" -le "${retries:-0}" ]
fi
check "the t = 0 output is kept" [ -s "$out/diverging/vtk/step_00000.vtu" ]

# An unknown solver: exit 1, one line naming the file and the key, no output folder.
sed 's/^alpha = 1.4/alpha = 1.4\nsolver = "pardiso"/' "$source/cases/lab/couette/case.toml" \
  > "$out/bad_solver.toml"
"$frana" run "$out/bad_solver.toml" -o "$out/bad_solver" > "$out/bad_solver.log" 2>&1
status=$?
check "unknown solver exits 1" [ $status -eq 1 ]
check "unknown solver: one line" [ "$(wc -l < "$out/bad_solver.log")" -eq 1 ]
check "unknown solver names file and key" grep -q "bad_solver.toml: numerics.solver" "$out/bad_solver.log"
check "unknown solver writes nothing" [ ! -e "$out/bad_solver" ]

# A free-slip wall that carries a velocity (the Couette lid): refused the same way, before any
# output.
sed 's/^\[\[wall\]\]   # the lid/[[wall]]   # the lid\nslip = true/' "$source/cases/lab/couette/case.toml" \
  > "$out/slip_wall.toml"
"$frana" run "$out/slip_wall.toml" -o "$out/slip_wall" > "$out/slip_wall.log" 2>&1
status=$?
check "slip wall exits 1" [ $status -eq 1 ]
check "slip wall: one line naming the wall" grep -q "slip_wall.toml: wall\[2\].slip" "$out/slip_wall.log"
check "slip wall writes nothing" [ ! -e "$out/slip_wall" ]

checks_done
