#!/usr/bin/env bash
# The historical cases' rasters are what their generators write: each cases/<event>/
# make_terrain.py, run into a scratch folder, reproduces the committed data/*.tif pixel for
# pixel (gdalinfo -checksum of every band) with the same size, geotransform and CRS.
# Usage: terrain_generators.sh SOURCE_DIR WORK_DIR
set -u
src=$1 work=$2
. "$(dirname "$0")/checks.sh"
rm -rf "$work" && mkdir -p "$work"
describe() { # the raster's size, geotransform, CRS and band checksums, without its path
  gdalinfo -checksum "$1" | grep -E "^Size is|^Origin|^Pixel Size|Checksum=|ID\[\"EPSG\",[0-9]+\]\]$"
}
for generator in "$src"/cases/*/make_terrain.py; do
  event=$(basename "$(dirname "$generator")")
  out="$work/$event"
  python3 "$generator" "$out" > "$work/$event.log" 2>&1
  check "$event: make_terrain.py runs" [ $? -eq 0 ]
  for committed in "$(dirname "$generator")"/data/*.tif; do
    name=$(basename "$committed")
    check "$event: writes $name" [ -s "$out/$name" ]
    check "$event: $name as committed" [ "$(describe "$committed")" = "$(describe "$out/$name")" ]
  done
done
checks_done
