#!/usr/bin/env bash
# `frana run` on a small [gis] case generated here (as gis_prepare.sh makes its grids): an ESRI
# ASCII DEM (+ .prj) of a plane rising eastwards at 30% with a paraboloid release, cut to an AOI
# around the release. A few steps on the sliding surface: the run completes, the basal nodes
# take part, the released volume stays near the prepared one, the steps carry the georeference;
# a case without [[basal]] surface = "gis" is refused in one line, before anything is written.
# Usage: gis_run.sh FRANA_EXECUTABLE WORK_DIR
set -u
frana=$1 work=$2
. "$(dirname "$0")/checks.sh"
rm -rf "$work" && mkdir -p "$work/data"

# 200 m x 150 m at 2 m pixels in UTM 33N, west edge 600200, south edge 5100000; the release
# (R = 30 m, 10 m deep) at x = 100 m, y = 75 m: pi R^2 D / 2 = 14137 m3.
grid() { # grid FILE dem|rupture
  awk -v expr="$2" 'BEGIN {
    nx = 100; ny = 75; px = 2; x0 = 600200; y0 = 5100000
    printf "ncols %d\nnrows %d\nxllcorner %d\nyllcorner %d\ncellsize %d\nNODATA_value -9999\n",
           nx, ny, x0, y0, px
    for (r = 0; r < ny; r++) {
      line = ""
      for (c = 0; c < nx; c++) {
        x = (c + 0.5) * px; y = (ny - r - 0.5) * px
        rr = ((x - 100)^2 + (y - 75)^2) / 900; slide = rr < 1 ? 10 * (1 - rr) : 0
        z = 1000 + 0.3 * x - (expr == "rupture" ? slide : 0)
        line = line sprintf("%.4f ", z)
      }
      print line
    }
  }' > "$1"
}
grid "$work/data/dem.asc" dem
grid "$work/data/rupture.asc" rupture
prj='PROJCS["WGS_1984_UTM_Zone_33N",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],PARAMETER["False_Easting",500000.0],PARAMETER["False_Northing",0.0],PARAMETER["Central_Meridian",15.0],PARAMETER["Scale_Factor",0.9996],PARAMETER["Latitude_Of_Origin",0.0],UNIT["Meter",1.0]]'
echo "$prj" > "$work/data/dem.prj"
echo "$prj" > "$work/data/rupture.prj"

case_text() { # case_text BASAL_LINES
  cat <<TOML
[case]
name = "gis_run"
[time]
dt = 0.01
end = 0.05
[[material]]
name = "rock"
model = "frictional"
density = 2500
viscosity = 1
friction_angle = 30
$1
[gis]
dem = "data/dem.asc"
crs = "EPSG:32633"
spacing = 4
aoi = [600245, 5100025, 600355, 5100125]
[[gis.release]]
name = "slide"
material = "rock"
rupture = "data/rupture.asc"
TOML
}
case_text '[[basal]]
surface = "gis"
slip = [{material = "rock", h_slip = 0.5, friction_angle = 10}]' > "$work/case.toml"

out="$work/out"
start=$(date +%s.%N)
"$frana" run "$work/case.toml" -o "$out" --threads 2 --quiet > "$work/run.stdout" 2> "$work/run.stderr"
code=$?
seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
check "run exits 0" [ $code -eq 0 ]
[ $code -eq 0 ] || cat "$work/run.stderr"
for f in initial.vtu case.h5 prepare.json summary.json steps.csv results.pvd; do
  check "$f written" [ -s "$out/$f" ]
done
summary="$out/summary.json"
check "summary status completed" grep -q '"status": "completed"' "$summary"
check "summary has 5 steps" grep -q '"steps": 5,' "$summary"
# basal_active: column of steps.csv by its header name; every step has basal nodes in the mesh.
basal=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "basal_active") c = i; next }
                 { if (min == "" || $c < min) min = $c } END { print min + 0 }' "$out/steps.csv")
check "basal_active > 0 on every step (least: $basal)" [ "$basal" -gt 0 ]
# The released volume: the run's kept mesh volume at the start and at the end against the
# prepared particles' volume (particles x h^3). The mesh does not reach the outer half spacing
# of the body, so it holds less than the particles; 40% is a bound on a body ~3 h thick.
flat=$(tr -d ' \n' < "$summary")
v0=$(echo "$flat" | grep -o '"volume_start":{"rock":[0-9.e+-]*' | sed 's/.*://')
v1=$(echo "$flat" | grep -o '"volume_end":{"rock":[0-9.e+-]*' | sed 's/.*://')
vp=$(tr -d ' \n' < "$out/prepare.json" | grep -o '"volume_particles":[0-9.e+-]*' | sed 's/.*://')
within() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a / b - 1; exit !(d < tol && d > -tol) }'; }
check "start volume within 40% of the prepared ($v0 vs $vp m3)" within "$v0" "$vp" 0.4
check "end volume within 5% of the start ($v1 vs $v0 m3)" within "$v1" "$v0" 0.05
check "the steps carry the CRS" grep -aq 'Name="crs_wkt"' "$out/vtk/step_00005.vtu"
check "the steps carry the origin" grep -aq 'Name="origin"' "$out/vtk/step_00005.vtu"
echo "run: $seconds s; least basal_active $basal; rock volume prepared $vp, start $v0, end $v1 m3"

# Continued from its checkpoint to t = 0.08 s.
"$frana" run "$work/case.toml" -o "$out" --threads 2 --quiet --restart --end-time 0.08 \
  > /dev/null 2> "$work/restart.stderr"
code=$?
check "restart exits 0" [ $code -eq 0 ]
[ $code -eq 0 ] || cat "$work/restart.stderr"
check "restart went on to 8 steps" grep -q '"steps": 8,' "$summary"
check "restart recorded" grep -q '"resumed_from": 0.05' "$summary"

# No [[basal]] surface = "gis": one line naming the case file and the key; nothing written.
case_text '' > "$work/nobasal.toml"
"$frana" run "$work/nobasal.toml" -o "$work/out_nobasal" > /dev/null 2> "$work/nobasal.stderr"
code=$?
check "no [[basal]]: exit 1" [ $code -eq 1 ]
check "no [[basal]]: one line" [ "$(wc -l < "$work/nobasal.stderr")" -eq 1 ]
check "no [[basal]]: names the case and the key" \
  grep -qF "$work/nobasal.toml: basal: a [gis] case needs" "$work/nobasal.stderr"
check "no [[basal]]: asks for surface = \"gis\"" grep -qF '[[basal]] surface = "gis"' "$work/nobasal.stderr"
check "no [[basal]]: nothing written" [ ! -e "$work/out_nobasal" ]
[ $code -eq 1 ] && [ "$(wc -l < "$work/nobasal.stderr")" -eq 1 ] || cat "$work/nobasal.stderr"
checks_done
