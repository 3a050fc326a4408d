"""Shared pieces of the historical cases' terrain generators (cases/*/make_terrain.py).

Standard library only; GDAL's command-line tools (Debian package gdal-bin) place the points
and write the rasters:

- ``to_crs(lon, lat, epsg)``: a WGS 84 longitude/latitude in a projected CRS (gdaltransform);
- ``Grid``: a north-up raster of square pixels, its pixel centres and their values;
- ``write_geotiff(path, grid, values, epsg)``: Float32 GeoTIFF with the CRS, DEFLATE with the
  floating-point predictor, written through an ESRI ASCII grid beside it and renamed into place,
  so that an interrupted run leaves the previous file or none.
"""

import math
import os
import subprocess
import sys
import tempfile


def to_crs(lon, lat, epsg):
    """(x, y) in EPSG:epsg of a WGS 84 point (gdaltransform takes longitude first)."""
    out = subprocess.run(
        ["gdaltransform", "-s_srs", "EPSG:4326", "-t_srs", f"EPSG:{epsg}", "-output_xy"],
        input=f"{lon} {lat}\n", capture_output=True, text=True, check=True)
    x, y = (float(v) for v in out.stdout.split()[:2])
    return x, y


class Grid:
    """nx x ny pixels of `pixel` metres; (west, south) is the lower-left corner of the raster."""

    def __init__(self, west, south, nx, ny, pixel):
        self.west, self.south, self.nx, self.ny, self.pixel = west, south, nx, ny, pixel

    def centres(self):
        """Pixel centres, row by row from the north edge (the raster's order)."""
        for r in range(self.ny):
            y = self.south + (self.ny - r - 0.5) * self.pixel
            yield [(self.west + (c + 0.5) * self.pixel, y) for c in range(self.nx)]

    def sample(self, f):
        """f(x, y) at every pixel centre: rows from the north edge; None is nodata."""
        return [[f(x, y) for (x, y) in row] for row in self.centres()]

    def integral(self, values):
        """Midpoint-rule integral of the values (None counts as 0), m^2 x unit."""
        return sum(v for row in values for v in row if v is not None) * self.pixel ** 2


NODATA = -9999.0


def write_geotiff(path, grid, values, epsg):
    """Writes `values` (from Grid.sample) as a Float32 GeoTIFF in EPSG:epsg."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        asc = os.path.join(tmp, "grid.asc")
        with open(asc, "w") as f:
            f.write(f"ncols {grid.nx}\nnrows {grid.ny}\n")
            f.write(f"xllcorner {grid.west:.3f}\nyllcorner {grid.south:.3f}\n")
            f.write(f"cellsize {grid.pixel}\nNODATA_value {NODATA}\n")
            for row in values:
                f.write(" ".join(f"{NODATA}" if v is None else f"{v:.2f}" for v in row))
                f.write("\n")
        part = os.path.join(tmp, "out.tif")
        subprocess.run(["gdal_translate", "-q", "-of", "GTiff", "-ot", "Float32",
                        "-a_srs", f"EPSG:{epsg}", "-a_nodata", f"{NODATA}",
                        "-co", "COMPRESS=DEFLATE", "-co", "PREDICTOR=3", asc, part], check=True)
        os.replace(part, path)


def smoothstep(e0, e1, x):
    """0 below e0, 1 above e1, a cubic with zero slopes at both ends in between."""
    if e1 == e0:
        return 0.0 if x < e0 else 1.0
    t = min(1.0, max(0.0, (x - e0) / (e1 - e0)))
    return t * t * (3.0 - 2.0 * t)


def smooth_max(a, b, k):
    """max(a, b) rounded over a width of about k (log-sum-exp), for creases without kinks."""
    m = max(a, b)
    return m + k * math.log(math.exp((a - m) / k) + math.exp((b - m) / k))


def report(lines):
    """The generator's summary on stdout, one figure a line."""
    for line in lines:
        print(line)
    sys.stdout.flush()
