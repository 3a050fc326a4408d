#!/usr/bin/env bash
# `frana post` on a synthetic OUT folder (envelope.h5, case.h5 with terrain and observations,
# probes.csv) written by the unit-test helper PostOutputs.WritesTheOutFolder: the files of
# OUT/post exist, no temporary is left, the GeoTIFFs carry the CRS and georeference
# (PostOutputs.GeoTiffsCarryTheCrs reads them with GDAL), the metrics hold the analytic numbers;
# bad input gives one line on stderr, exit code 1, and writes nothing.
# Usage: post.sh FRANA_EXECUTABLE UNIT_TEST_EXECUTABLE WORK_DIR
set -u
frana=$1 unit=$2 work=$3
. "$(dirname "$0")/checks.sh"
rm -rf "$work" && mkdir -p "$work"
out=$work/out

FRANA_POST_FIXTURE_DIR=$out "$unit" --gtest_filter=PostOutputs.WritesTheOutFolder >/dev/null
check "fixture written" test -f "$out/envelope.h5" -a -f "$out/case.h5"

"$frana" post "$out" >"$work/stdout" 2>"$work/stderr"
rc=$?
check "post exits 0" test "$rc" -eq 0
check "post prints where" grep -q "files in $out/post" "$work/stdout"
for f in terrain.tif max_flow_height_rock.tif max_surface_elevation.tif max_wave_height.tif \
         max_speed.tif arrival_time_rock.tif deposit_thickness.tif runup.geojson \
         shoreline_initial.geojson deposit_outline.geojson runup_profile.csv metrics.json report.md; do
  check "$f exists" test -s "$out/post/$f"
done
if command -v gnuplot >/dev/null 2>&1; then
  for f in overview.png max_wave_height.png runup_profile.png probe_front.png probe_F.png; do
    check "$f exists" test -s "$out/post/$f"
  done
  check "no warning with gnuplot" test ! -s "$work/stderr"
fi
check "no temporary left" test -z "$(find "$out/post" -name '.*' | head -1)"
check "GeoJSON in the CRS" grep -q 'EPSG::32633' "$out/post/runup.geojson"
FRANA_POST_CHECK_DIR=$out/post "$unit" --gtest_filter=PostOutputs.GeoTiffsCarryTheCrs \
  >"$work/check.log" 2>&1
check "GeoTIFFs carry the CRS" grep -q '\[  PASSED  \] 1 test' "$work/check.log"
# The trimline lies 20 m outside the analytic run-up circle.
mean=$(sed -n 's/.*"mean_distance_observed_to_simulated_m": \([0-9.]*\).*/\1/p' "$out/post/metrics.json")
check "trimline distance 20 +- 1 m ($mean)" awk -v m="$mean" 'BEGIN { exit !(m > 19 && m < 21) }'
check "report names the case" grep -q '^# synthetic: postprocess' "$out/post/report.md"

# An observed trimline given on the command line (GeoJSON in the CRS), and a threshold.
cat >"$work/trim.geojson" <<JSON
{"type": "FeatureCollection",
 "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32633"}},
 "features": [{"type": "Feature", "properties": {},
   "geometry": {"type": "LineString", "coordinates": [[600690, 5100400], [600690, 5100600]]}}]}
JSON
"$frana" post "$out" --trimline "$work/trim.geojson" --threshold 2 >/dev/null 2>&1
check "post with --trimline" test $? -eq 0
check "trimline from the file" grep -q "trim.geojson" "$out/post/metrics.json"
check "threshold 2 m" grep -q '"deposit_threshold": 2.0' "$out/post/metrics.json"

# Bad input: one line on stderr, exit code 1, nothing written.
bad() { # bad NAME EXPECTED_TEXT ARGS...
  local name=$1 text=$2; shift 2
  rm -rf "$work/bad" && mkdir -p "$work/bad"
  "$frana" post "$@" >/dev/null 2>"$work/bad.err"
  local rc=$?
  check "$name: exit 1" test "$rc" -eq 1
  check "$name: one line" test "$(wc -l <"$work/bad.err")" -eq 1
  check "$name: says what" grep -q -- "$text" "$work/bad.err"
  check "$name: nothing written" test ! -e "$work/bad/post"
}
bad "no envelope" "$work/bad: has no envelope.h5 (expected the output folder of frana run" "$work/bad"
bad "no folder" "$work/none: no such folder" "$work/none"
rm -rf "$work/bad2" && mkdir -p "$work/bad2" && cp "$out/envelope.h5" "$out/case.h5" "$work/bad2/"
for t in 0 -1; do
  "$frana" post "$work/bad2" --threshold "$t" >/dev/null 2>"$work/bad.err"
  check "threshold $t: exit 1" test $? -eq 1
  check "threshold $t: one line" test "$(wc -l <"$work/bad.err")" -eq 1
  check "threshold $t: says what" grep -q -- "--threshold: .* (expected a deposit thickness in metres > 0)" "$work/bad.err"
done
echo "not a vector file" >"$work/trim.txt"
"$frana" post "$work/bad2" --trimline "$work/trim.txt" >/dev/null 2>"$work/bad.err"
check "bad trimline: exit 1" test $? -eq 1
check "bad trimline: one line" test "$(wc -l <"$work/bad.err")" -eq 1
check "bad trimline: names it" grep -q -- "--trimline: $work/trim.txt: cannot read" "$work/bad.err"
head -c 2000 "$out/envelope.h5" >"$work/bad2/envelope.h5"
"$frana" post "$work/bad2" >/dev/null 2>"$work/bad.err"
check "truncated envelope: exit 1" test $? -eq 1
check "truncated envelope: one line" test "$(wc -l <"$work/bad.err")" -eq 1
check "truncated envelope: names it" grep -q "$work/bad2/envelope.h5: " "$work/bad.err"
check "bad input: nothing written" test ! -e "$work/bad2/post"
checks_done
