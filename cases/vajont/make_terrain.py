#!/usr/bin/env python3
"""Idealised pre-event terrain of the Vajont valley (9 October 1963) and the slide's rupture surface.

Not a survey: analytic surfaces sized to the published dimensions (README.md lists them with
their sources). Writes, in EPSG:32633 (WGS 84 / UTM 33N) at the real location:

  data/dem.tif      pre-event terrain, m a.s.l.
  data/rupture.tif  the chair-shaped sliding surface under the slide (the terrain elsewhere)

Local frame of the construction: u east along the valley axis from the dam, v north across it.
The valley floor rises from 500 m at the dam to the lake level 2.8 km upstream (the lake is
closed inside the area); the flanks are a narrow gorge near the dam opening upstream into a
35 deg V, the north flank easing off above ~1100 m (Casso), the south flank (Monte Toc) not.
The dam is part of the terrain, as on a DEM of the valley with its reservoir: a ridge across
the gorge with a crest 50 m wide at 722.5 m and 45 deg faces (the arch itself is 3.4 m thick at
the crest, but a crest narrower than the node spacing could fall between two node rows).
The rupture surface is a chair: a near-horizontal seat 60 m above the valley floor from the
toe, a 50 deg back scarp to the crown, about 2 km along the valley, tapered at both ends.

Usage: python3 cases/vajont/make_terrain.py [OUTPUT_FOLDER]   (default: the data/ beside this file)
"""

import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import terrain  # noqa: E402

EPSG = 32633
DAM_LON, DAM_LAT = 12.3289, 46.2672  # the dam (arch), west end of the valley
LAKE = 700.0          # reservoir level on 9 October 1963, m a.s.l.
FLOOR_DAM = 500.0     # gorge floor at the dam
CREST = 722.5         # dam crest
DAM_HALF_WIDTH = 25.0  # half the crest's width in the terrain, m
LAKE_END = 2800.0     # the floor reaches the lake level this far upstream
U_MIN, U_MAX = -500.0, 3500.0   # the area: 4 km along the valley ...
V_MIN, V_MAX = -1500.0, 1500.0  # ... and 3 km across it
PIXEL = 10.0

FLANK = math.tan(math.radians(35.0))  # flanks upstream of the gorge
GORGE = math.tan(math.radians(70.0))  # gorge walls at the dam
GORGE_DEPTH = 250.0                   # height of the gorge walls above the floor at the dam
ROUND = 30.0                          # radius of the valley bottom's rounding, m
NORTH_KNEE = 600.0                    # above this height over the floor the north flank eases ...
NORTH_UPPER = 0.3                     # ... to this slope

SEAT = 60.0                           # the chair's seat above the valley floor
SEAT_TILT = 0.05                      # the seat rises slightly into the mountain
SCARP = math.tan(math.radians(50.0))  # back scarp
SEAT_WIDTH = 612.0                    # distance from the axis at which the scarp starts
SLIDE_U = (500.0, 2500.0)             # the slide's extent along the valley
TAPER = 350.0                         # length over which its depth fades at each end


def floor(u):
    """Valley floor: 500 m at the dam rising as t^3 to the lake level at LAKE_END; the gorge
    falls away 15 % downstream of the dam."""
    if u < 0.0:
        return FLOOR_DAM + 0.15 * u
    t = min(u / LAKE_END, 1.3)
    return FLOOR_DAM + (LAKE - FLOOR_DAM) * t ** 3


def height(u, d, north):
    """Height above the floor at distance d from the axis."""
    d = math.hypot(d, ROUND) - ROUND
    gorge = 1.0 - terrain.smoothstep(0.0, 600.0, u)  # 1 at the dam, 0 from 600 m upstream
    steep = FLANK + (GORGE - FLANK) * gorge
    knee = GORGE_DEPTH * gorge
    # the gorge walls up to `knee`, then the 35 deg flank (smooth minimum of the two lines)
    g = -terrain.smooth_max(-steep * d, -(knee * (1.0 - FLANK / steep) + FLANK * d), 8.0)
    if north and g > NORTH_KNEE:
        g = NORTH_KNEE + NORTH_UPPER * (g - NORTH_KNEE) + (1.0 - NORTH_UPPER) * 40.0 * (
            1.0 - math.exp(-(g - NORTH_KNEE) / 40.0))
    return g


def dem(u, v):
    ground = floor(u) + height(u, abs(v), v > 0.0)
    return max(ground, CREST - max(0.0, abs(u) - DAM_HALF_WIDTH))


def rupture(u, v):
    """The chair under the slide; the terrain itself elsewhere (zero thickness), so that the two
    rasters interpolate alike outside the slide, which a nodata edge would not."""
    if v >= 0.0 or not (SLIDE_U[0] < u < SLIDE_U[1]):
        return dem(u, v)
    n = -v
    zf = floor(u)
    chair = zf + SEAT + SEAT_TILT * n + max(0.0, SCARP * (n - SEAT_WIDTH))
    taper = terrain.smoothstep(SLIDE_U[0], SLIDE_U[0] + TAPER, u) * (
        1.0 - terrain.smoothstep(SLIDE_U[1] - TAPER, SLIDE_U[1], u))
    z = dem(u, v)
    depth = (z - chair) * taper
    return z - max(depth, 0.0)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "data")
    x_dam, y_dam = terrain.to_crs(DAM_LON, DAM_LAT, EPSG)
    # grid aligned to whole metres
    west, south = math.floor(x_dam + U_MIN), math.floor(y_dam + V_MIN)
    grid = terrain.Grid(west, south, int((U_MAX - U_MIN) / PIXEL), int((V_MAX - V_MIN) / PIXEL),
                        PIXEL)
    local = lambda f: lambda x, y: f(x - x_dam, y - y_dam)  # noqa: E731
    z = grid.sample(local(dem))
    r = grid.sample(local(rupture))
    terrain.write_geotiff(os.path.join(out, "dem.tif"), grid, z, EPSG)
    terrain.write_geotiff(os.path.join(out, "rupture.tif"), grid, r, EPSG)

    slide = [[(a - b) if b is not None else None for a, b in zip(za, ra)] for za, ra in zip(z, r)]
    lake = [[max(0.0, LAKE - a) if (xy[0] > x_dam) else 0.0 for a, xy in zip(za, row)]
            for za, row in zip(z, grid.centres())]
    # the lake: the pre-event terrain (slide included) below the level, upstream of the dam
    terrain.report([
        f"vajont: grid {grid.nx} x {grid.ny} pixels of {PIXEL:g} m, west {west}, south {south}"
        f" (EPSG:{EPSG}); dam at ({x_dam:.1f}, {y_dam:.1f})",
        f"vajont: terrain {min(min(row) for row in z):.1f} to {max(max(row) for row in z):.1f} m",
        f"vajont: slide volume {grid.integral(slide) / 1e6:.1f} e6 m3 (published about 270e6)",
        f"vajont: lake volume at {LAKE:g} m {grid.integral(lake) / 1e6:.1f} e6 m3"
        f" (published about 115e6)",
    ])


if __name__ == "__main__":
    main()
