#!/usr/bin/env bash
# `frana prepare | info | run` on a small [gis] case generated here: ESRI ASCII grids (+ .prj) of
# an inclined plane with a paraboloid rupture and a bowl holding a reservoir, a trimline in
# GeoJSON. Checks the outputs, their volumes, and that bad input writes nothing.
# Usage: gis_prepare.sh FRANA_EXECUTABLE WORK_DIR
set -u
frana=$1 work=$2
. "$(dirname "$0")/checks.sh"
rm -rf "$work" && mkdir -p "$work/data"

# 400 m x 300 m at 2 m pixels in UTM 33N, west edge 600000, south edge 5100000. The plane rises
# eastwards at 30%; a bowl 50 m deep (radius 60 m) sits at x = 80 m; the paraboloid release
# (R = 50 m, 15 m deep) at x = 260 m. Release volume pi R^2 D / 2 = 58905 m3.
grid() { # grid FILE EXPRESSION(x, y)
  awk -v expr="$2" 'BEGIN {
    nx = 200; ny = 150; px = 2; x0 = 600000; y0 = 5100000
    printf "ncols %d\nnrows %d\nxllcorner %d\nyllcorner %d\ncellsize %d\nNODATA_value -9999\n",
           nx, ny, x0, y0, px
    for (r = 0; r < ny; r++) {
      line = ""
      for (c = 0; c < nx; c++) {
        x = (c + 0.5) * px; y = (ny - r - 0.5) * px
        plane = 1000 + 0.3 * x
        rb = ((x - 80)^2 + (y - 150)^2) / 3600; bowl = rb < 1 ? 50 * (1 - rb) : 0
        rr = ((x - 260)^2 + (y - 150)^2) / 2500; slide = rr < 1 ? 15 * (1 - rr) : 0
        z = plane - bowl - (expr == "rupture" ? slide : 0) + (expr == "above" ? (slide > 0) * 2 : 0)
        line = line sprintf("%.4f ", z)
      }
      print line
    }
  }' > "$1"
}
grid "$work/data/dem.asc" dem
grid "$work/data/rupture.asc" rupture
grid "$work/data/above.asc" above
prj='PROJCS["WGS_1984_UTM_Zone_33N",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],PARAMETER["False_Easting",500000.0],PARAMETER["False_Northing",0.0],PARAMETER["Central_Meridian",15.0],PARAMETER["Scale_Factor",0.9996],PARAMETER["Latitude_Of_Origin",0.0],UNIT["Meter",1.0]]'
echo "$prj" > "$work/data/dem.prj"
echo "$prj" > "$work/data/rupture.prj"
echo "$prj" > "$work/data/above.prj"
cat > "$work/data/trimline.geojson" <<'JSON'
{"type": "FeatureCollection",
 "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32633"}},
 "features": [{"type": "Feature", "properties": {},
   "geometry": {"type": "LineString", "coordinates": [[600040, 5100100], [600120, 5100200]]}}]}
JSON

case_text() { # case_text EXTRA_GIS_LINES
  cat <<TOML
[case]
name = "gis_cli"
[[material]]
name = "rock"
model = "frictional"
density = 2500
viscosity = 1
friction_angle = 30
[[material]]
name = "water"
model = "newtonian"
density = 1000
viscosity = 1e-3
[[basal]]
surface = "gis"
slip = [{material = "rock", h_slip = 0.5, friction_angle = 25}]
[gis]
dem = "data/dem.asc"
crs = "EPSG:32633"
spacing = 5
aoi = [600005, 5100005, 600395, 5100295]
$1
TOML
}
good='[[gis.release]]
name = "slide"
material = "rock"
rupture = "data/rupture.asc"
[[gis.reservoir]]
name = "lake"
material = "water"
level = 1003
seed = [600080, 5100150]
[gis.observations]
trimline = "data/trimline.geojson"
runout_length = 350
source = "synthetic"'
case_text "$good" > "$work/case.toml"

out="$work/out"
"$frana" prepare "$work/case.toml" -o "$out" --threads 2 > "$work/prepare.stdout" 2> "$work/prepare.stderr"
check "prepare exits 0" [ $? -eq 0 ]
for f in initial.vtu case.h5 prepare.json releases.geojson reservoirs.geojson; do
  check "$f written" [ -s "$out/$f" ]
done
check "no temporary files left" [ "$(find "$out" -name '.*.tmp.*' | wc -l)" -eq 0 ]
json="$out/prepare.json"
check "prepare.json has the CRS as WKT" grep -q '"crs": "PROJCRS\[\\"WGS 84 / UTM zone 33N' "$json"
check "prepare.json has the origin" grep -q '"origin": \[' "$json"
check "prepare.json counts basal nodes" grep -Eq '"basal": [1-9]' "$json"
check "prepare.json counts rock particles" grep -Eq '"rock": [1-9]' "$json"
check "prepare.json counts water particles" grep -Eq '"water": [1-9]' "$json"
check "no warnings (the lake is held by its bowl)" grep -q '"warnings": \[\]' "$json"
check "initial.vtu carries the origin and CRS" grep -aq 'Name="crs_wkt"' "$out/initial.vtu"
check "releases.geojson names the body" grep -q '"name": "slide"' "$out/releases.geojson"
check "reservoirs.geojson names the lake" grep -q '"name": "lake"' "$out/reservoirs.geojson"
# Volumes: particles within 2% of the rasters; the release within 2% of pi R^2 D / 2.
volumes=$(tr -d ' \n' < "$json" | grep -o '"volume_raster":[0-9.e+-]*,"volume_particles":[0-9.e+-]*' |
          sed 's/"volume_raster"://; s/,"volume_particles":/ /')
within() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a / b - 1; exit !(d < tol && d > -tol) }'; }
set -- $volumes
check "release particles within 2% of the raster volume" within "$2" "$1" 0.02
check "release volume within 2% of pi R^2 D / 2" within "$2" 58904.9 0.02
check "reservoir particles within 2% of the raster volume" within "$4" "$3" 0.02
check "prepare prints the bodies" grep -q 'release   slide' "$work/prepare.stdout"

"$frana" info "$work/case.toml" > "$work/info.stdout" 2>&1
check "info exits 0" [ $? -eq 0 ]
check "info prints counts" grep -q 'basal .* nodes' "$work/info.stdout"
check "info prints volumes" grep -q 'reservoir lake' "$work/info.stdout"

# `frana run` prepares the case itself (tests/cli/gis_run.sh checks the run): two steps here,
# the water of the lake (no slip law: no-slip) and the rock on one sliding surface.
"$frana" run "$work/case.toml" -o "$work/run" --threads 2 --quiet --end-time 0.002 \
  > /dev/null 2> "$work/run.stderr"
code=$?
check "run exits 0" [ $code -eq 0 ]
[ $code -eq 0 ] || cat "$work/run.stderr"
check "run prepared the case" [ -s "$work/run/case.h5" ]
check "run completed" grep -q '"status": "completed"' "$work/run/summary.json"

# Bad input: exit 1, one line naming the case file, the key and the problem; nothing written.
bad() { # bad NAME WORDS CASE_TEXT
  local name=$1 words=$2 file="$work/$1.toml" o="$work/out_$1" ok=true
  printf '%s\n' "$3" > "$file"
  (if [ -n "${limit_address_space:-}" ]; then ulimit -v "$limit_address_space"; fi
   exec "$frana" prepare "$file" -o "$o") > /dev/null 2> "$work/$name.stderr"
  [ $? -eq 1 ] || ok=false
  [ "$(wc -l < "$work/$name.stderr")" -eq 1 ] || ok=false
  grep -qF -- "$file" "$work/$name.stderr" || ok=false
  grep -qF -- "$words" "$work/$name.stderr" || ok=false
  [ -e "$o" ] && ok=false
  $ok || { echo "  stderr: $(cat "$work/$name.stderr")"; }
  check "bad input: $name" $ok
}
cp "$work/data/dem.asc" "$work/data/nocrs.asc"
bad no_crs "gis.dem: $work/data/nocrs.asc: has no CRS" "$(case_text "$good" | sed 's/dem.asc/nocrs.asc/')"
bad missing_dem "cannot read (no such file)" "$(case_text "$good" | sed 's/dem.asc/none.asc/')"
bad rupture_above "gis.release[1].rupture: $work/data/above.asc: the rupture surface is above the DEM at" "$(case_text "$good" | sed 's/rupture.asc/above.asc/')"
bad low_level "gis.reservoir[1].level: 900 m is below the whole basin" "$(case_text "$good" | sed "s/level = 1003/level = 900/")"
bad seed_outside "gis.reservoir[1].seed: the seed" "$(case_text "$good" | sed 's/seed = \[600080/seed = [590000/')"
bad aoi_outside "gis.aoi: the area of interest" "$(case_text "$good" | sed 's/aoi = \[600005, 5100005, 600395, 5100295\]/aoi = [700000, 5100000, 700400, 5100300]/')"
bad unknown_key "gis.spacng: unknown key" "$(case_text "$good" | sed 's/^spacing = 5$/spacing = 5\nspacng = 5/')"
bad spacing_mismatch "numerics.spacing: 4 differs from gis.spacing = 5" "$(case_text "$good" | sed 's/^\[gis\]$/[numerics]\nspacing = 4\n[gis]/')"
# The memory guard, at its two stages, under an address-space limit (not under the sanitizers,
# whose shadow memory takes terabytes of it): 11 million grid nodes before the DEM is
# resampled, then the grid and the bodies' columns before any node is made.
if [ -z "${ASAN_OPTIONS:-}" ]; then
  limit_address_space=4194304 bad memory_grid "gis.spacing: 0.1 m asks for about 1.13e+07 nodes" \
    "$(case_text "$good" | sed 's/^spacing = 5$/spacing = 0.1/')"
  limit_address_space=1048576 bad memory_bodies "gis.spacing: 1 m asks for about" \
    "$(case_text "$good" | sed 's/^spacing = 5$/spacing = 1/')"
fi
checks_done
