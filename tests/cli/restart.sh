#!/usr/bin/env bash
# Checkpoint, restart, clean stops and crash-safe outputs of `frana run` (docs/reliability.md):
# - a run to T and a run to T/2 resumed to T give the same probes.csv and the same final
#   state, bitwise, with one thread; a resumed run drops probes.csv rows after the checkpoint
#   and a line cut by a crash, and the .pvd lists each time once;
# - the same on two threads, whose runs are also bitwise the one-thread run's;
# - SIGTERM mid-run (adaptive time step): exit 4, a line saying how to resume, a readable
#   checkpoint, and the resumed run ends bitwise where an unbroken one does;
# - a second signal stops at once and leaves only complete files;
# - a checkpoint of another case, a truncated or corrupted one, a missing one: exit 1, one line;
# - an unwritable output folder and a full disk: exit 5, one line, the last checkpoint kept;
# - a diverging run names the worst node, its material and position.
# Usage: restart.sh FRANA_EXECUTABLE SOURCE_DIR OUT_DIR
set -u
frana=$1 source=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
source "$(dirname "${BASH_SOURCE[0]}")/checks.sh"
case_file=$source/tests/cli/data/restart_case.toml
run() { "$frana" run "$@" --threads 1 --quiet; }
one_line() { [ "$(grep -c . "$1")" -eq 1 ]; }
no_temporaries() { [ "$(find "$1" -name '.*.tmp.*' | wc -l)" -eq 0 ]; }
last_vtu() { ls "$1"/vtk/step_*.vtu | tail -1; }

# --- T versus T/2 + restart, fixed time step ---------------------------------------------------
run "$case_file" -o "$out/full" > "$out/full.log" 2>&1
check "full run exits 0" [ $? -eq 0 ]
check "full run writes checkpoint.h5" [ -s "$out/full/checkpoint.h5" ]
check "summary has the checkpoint time" grep -q '"checkpoint_time": 0.06' "$out/full/summary.json"
check "no temporary file left" no_temporaries "$out/full"

run "$case_file" -o "$out/half" --end-time 0.03 > "$out/half.log" 2>&1
check "half run exits 0" [ $? -eq 0 ]
# What a crash in the middle of a later step leaves: rows after the checkpoint, a cut line.
mv "$out/half/probes.csv" "$out/half/probes.csv.part"
echo "0.031,1,2,3,4,5,6" >> "$out/half/probes.csv.part"
printf '0.032,1,2' >> "$out/half/probes.csv.part"
run "$case_file" -o "$out/half" --restart > "$out/resume.log" 2>&1
check "resumed run exits 0" [ $? -eq 0 ]
check "resumed probes.csv is the unbroken run's, byte for byte" cmp -s "$out/full/probes.csv" "$out/half/probes.csv"
check "no probes.csv.part left" [ ! -e "$out/half/probes.csv.part" ]
check "final state bitwise equal (last .vtu)" cmp -s "$(last_vtu "$out/full")" "$(last_vtu "$out/half")"
check "steps.csv continues: one row per step" [ "$(wc -l < "$out/half/steps.csv")" -eq 61 ]
check "every .pvd time once" [ -z "$(grep -o 'timestep="[^"]*"' "$out/half/results.pvd" | sort | uniq -d)" ]
check "the .pvd has every output time of the unbroken run" \
  [ -z "$(comm -23 <(grep -o 'timestep="[^"]*"' "$out/full/results.pvd" | sort) \
                   <(grep -o 'timestep="[^"]*"' "$out/half/results.pvd" | sort))" ]
check "summary records the restart" grep -q '"resumed_from": 0.03' "$out/half/summary.json"

# --- the same on two threads: the tets come out of the parallel Delaunay in a canonical order
two() { "$frana" run "$@" --threads 2 --quiet; }
two "$case_file" -o "$out/full_2" > "$out/full_2.log" 2>&1
two "$case_file" -o "$out/half_2" --end-time 0.03 > "$out/half_2.log" 2>&1
two "$case_file" -o "$out/half_2" --restart > "$out/resume_2.log" 2>&1
check "2 threads: resumed probes.csv is the unbroken run's, byte for byte" \
  cmp -s "$out/full_2/probes.csv" "$out/half_2/probes.csv"
check "2 threads: final state bitwise equal (last .vtu)" \
  cmp -s "$(last_vtu "$out/full_2")" "$(last_vtu "$out/half_2")"
check "2 threads: probes.csv is the 1-thread run's, byte for byte" \
  cmp -s "$out/full/probes.csv" "$out/full_2/probes.csv"
check "summary counts all steps" grep -q '"steps": 60' "$out/half/summary.json"

# --- with the last step's mesh in the checkpoint: without it the first remesh after the restart
# would forget what the alpha test consults. resumed_like_unbroken LABEL TAG COLUMN NUMERICS:
# the case with the [numerics] lines NUMERICS, run whole and stopped at t = 0.037 s and resumed
# (the step after 0.037 s keeps tets by that mesh, counted in steps.csv COLUMN; a restart that
# lost the mesh would not).
resumed_like_unbroken() {
  local label=$1 tag=$2 column=$3 numerics=$4
  local variant=$out/${tag}_case.toml
  sed "s/^spacing = 0.005\$/spacing = 0.005\n$numerics/" "$case_file" > "$variant"
  run "$variant" -o "$out/full_$tag" > "$out/full_$tag.log" 2>&1
  run "$variant" -o "$out/half_$tag" --end-time 0.037 > "$out/half_$tag.log" 2>&1
  run "$variant" -o "$out/half_$tag" --restart > "$out/resume_$tag.log" 2>&1
  check "$label: resumed run exits 0" [ $? -eq 0 ]
  check "$label: the first step after the restart keeps tets by the last mesh" \
    [ "$(awk -F, -v name="$column" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i }
                  NR > 1 && $2 > 0.0371 && !done { print $c; done = 1 }' "$out/half_$tag/steps.csv")" -gt 0 ]
  check "$label: resumed probes.csv is the unbroken run's, byte for byte" \
    cmp -s "$out/full_$tag/probes.csv" "$out/half_$tag/probes.csv"
  check "$label: final state bitwise equal (last .vtu)" \
    cmp -s "$(last_vtu "$out/full_$tag")" "$(last_vtu "$out/half_$tag")"
}
# The advected domain (numerics.advected_alpha), with the strong free-surface rows: the step
# after 0.037 s was found with them.
resumed_like_unbroken "advected domain" adv advected_kept 'advected_alpha = 2.0\nfree_surface = "strong"'
# The alpha shape's memory (numerics.memory_alpha, drop_splash): the same mesh, read for its
# edges and contacts.
resumed_like_unbroken "alpha memory" mem remembered_kept 'memory_alpha = 2.0\ndrop_splash = true'

# --- SIGTERM, adaptive time step ---------------------------------------------------------------
sed 's/^dt = 1e-3$/dt = 1e-3\nadaptive = true\ncourant = 0.3\ndt_max = 2e-3/' "$case_file" > "$out/adaptive.toml"
run "$out/adaptive.toml" -o "$out/adaptive_full" > "$out/adaptive_full.log" 2>&1
check "adaptive run exits 0" [ $? -eq 0 ]
"$frana" run "$out/adaptive.toml" -o "$out/adaptive" --threads 1 --quiet > "$out/sigterm.log" 2>&1 &
pid=$!
for _ in $(seq 600); do # until some steps are done
  [ "$(cat "$out/adaptive/probes.csv.part" 2>/dev/null | wc -l)" -ge 8 ] && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
status=$?
check "SIGTERM: exit code 4" [ $status -eq 4 ]
check "SIGTERM: says how to resume" grep -q -- "resume with: frana run .* --restart" "$out/sigterm.log"
check "SIGTERM: summary status stopped" grep -q '"status": "stopped"' "$out/adaptive/summary.json"
check "SIGTERM: probes.csv closed" [ -s "$out/adaptive/probes.csv" ]
check "SIGTERM: no temporary file left" no_temporaries "$out/adaptive"
cp "$out/adaptive/checkpoint.h5" "$out/stopped_checkpoint.h5"
run "$out/adaptive.toml" -o "$out/adaptive" --restart > "$out/sigterm_resume.log" 2>&1
check "SIGTERM: resume exits 0" [ $? -eq 0 ]
check "SIGTERM: resumed probes.csv equals the unbroken run's" cmp -s "$out/adaptive_full/probes.csv" "$out/adaptive/probes.csv"
check "SIGTERM: final state bitwise equal" cmp -s "$(last_vtu "$out/adaptive_full")" "$(last_vtu "$out/adaptive")"

# --- a second signal stops at once ---------------------------------------------------------------
"$frana" run "$out/adaptive.toml" -o "$out/twice" --threads 1 --quiet > "$out/twice.log" 2>&1 &
pid=$!
for _ in $(seq 600); do
  [ -s "$out/twice/results.pvd" ] && break
  sleep 0.05
done
kill -INT $pid; sleep 0.02; kill -INT $pid # apart: two pending SIGINTs would merge into one
wait $pid
status=$?
check "second signal: killed by SIGINT (exit 130)" [ $status -eq 130 ]
check "second signal: the .pvd on disk is complete" grep -q '</VTKFile>' "$out/twice/results.pvd"

# --- bad checkpoints -----------------------------------------------------------------------------
cp -r "$out/half" "$out/other"
sed 's/^name = "restart_dambreak"/name = "changed"/' "$case_file" > "$out/changed.toml"
run "$out/changed.toml" -o "$out/other" --restart > "$out/changed.log" 2>&1
check "another case: exit 1" [ $? -eq 1 ]
check "another case: one line naming the hash" grep -q "checkpoint.h5: written for a case file with hash" "$out/changed.log"
check "another case: one line" one_line "$out/changed.log"
size=$(stat -c %s "$out/half/checkpoint.h5")
for damage in truncated corrupted; do
  mkdir -p "$out/$damage" && cp "$out/half/probes.csv" "$out/half/steps.csv" "$out/$damage/"
  if [ $damage = truncated ]; then
    head -c $((size / 2)) "$out/half/checkpoint.h5" > "$out/$damage/checkpoint.h5"
  else # overwrite 64 bytes in the middle (particle data) with other bytes
    cp "$out/half/checkpoint.h5" "$out/$damage/checkpoint.h5"
    printf '%064d' 7 | dd of="$out/$damage/checkpoint.h5" bs=1 seek=$((size / 2)) conv=notrunc status=none
  fi
  run "$case_file" -o "$out/$damage" --restart > "$out/$damage.log" 2>&1
  check "$damage checkpoint: exit 1" [ $? -eq 1 ]
  check "$damage checkpoint: one line naming the file" grep -q "$damage/checkpoint.h5" "$out/$damage.log"
  check "$damage checkpoint: one line" one_line "$out/$damage.log"
done
run "$case_file" -o "$out/nothing" --restart > "$out/nothing.log" 2>&1
check "no checkpoint: exit 1" [ $? -eq 1 ]
check "no checkpoint: one line naming it" grep -q "nothing/checkpoint.h5" "$out/nothing.log"

# --- unwritable output, full disk ---------------------------------------------------------------
echo "a file, not a folder" > "$out/not_a_folder"
run "$case_file" -o "$out/not_a_folder" > "$out/unwritable.log" 2>&1
check "unwritable OUT: exit 5" [ $? -eq 5 ]
check "unwritable OUT: one line" one_line "$out/unwritable.log"
# A file-size limit makes every write beyond 64 KiB fail as a full disk does (EFBIG).
mkdir -p "$out/full_disk" && cp "$out/stopped_checkpoint.h5" "$out/full_disk/checkpoint.h5"
cp "$out/full_disk/checkpoint.h5" "$out/full_disk_before.h5"
# (PMIX_MCA_gds=hash: Open MPI's start-up then needs no shared-memory files, which the limit
# would refuse.)
(ulimit -f 64; trap '' XFSZ; PMIX_MCA_gds=hash exec "$frana" run "$out/adaptive.toml" -o "$out/full_disk" --restart \
   --threads 1 --quiet) > "$out/full_disk.log" 2>&1
check "full disk: exit 5" [ $? -eq 5 ]
check "full disk: one line saying what is kept" grep -q "cannot write.*checkpoint.*is kept" "$out/full_disk.log"
check "full disk: one line" one_line "$out/full_disk.log"
check "full disk: the last checkpoint is intact" cmp -s "$out/full_disk_before.h5" "$out/full_disk/checkpoint.h5"
check "full disk: no temporary file left" no_temporaries "$out/full_disk"

# --- divergence names the worst node -------------------------------------------------------------
# (With the strong free-surface rows it diverges at its first step; the weak condition holds it
# longer.)
sed -e 's/^dt = 1e-3$/dt = 0.05\ndt_max = 0.05/' -e 's/^end = 0.06$/end = 1/' \
  -e 's/^spacing = 0.005$/spacing = 0.005\nfree_surface = "strong"/' "$case_file" > "$out/diverging.toml"
run "$out/diverging.toml" -o "$out/diverging" > "$out/diverging.log" 2>&1
check "diverging: exit 2" [ $? -eq 2 ]
# (Its first step's failed solves are retried at smaller steps: t is that of the last try.)
check "diverging: names the node, its material and position" \
  grep -Eq "diverged at step 1, t = [0-9.e-]+ s: .*node [0-9]* \(water\) at \(" "$out/diverging.log"
check "diverging: one line" one_line "$out/diverging.log"

checks_done
