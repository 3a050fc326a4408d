#!/usr/bin/env python3
"""Idealised pre-event terrain and rupture surface of the Frank Slide (Turtle Mountain, Alberta,
29 April 1903), built from published dimensions: NOT a survey (README.md).

Writes, in EPSG:32611 (UTM 11N), 10 m pixels, 5 km east-west x 3.2 km north-south:

- data/dem.tif      pre-event terrain;
- data/rupture.tif  sliding-surface elevation: the base of the source slab under it, equal to
                    the DEM elsewhere (docs/gis.md: thickness t = DEM - rupture; t <= 0 is
                    not in the body).

Usage: python3 cases/frank/make_terrain.py   (standard library + gdal-bin; rewrites both files)

Frame of the design: u along the slide's direction (azimuth FLOW_AZIMUTH, roughly ENE, across
the valley), v along the valley (u turned 90 degrees anticlockwise, i.e. towards the NNW),
origin at the summit of Turtle Mountain (49.5769 N, 114.4122 W). The profile along u:

- west flank rising eastwards at 0.45 to the summit ridge (2200 m at v = 0, lower along the
  ridge away from the slide);
- the east face, 1.14 (49 degrees) where the slab sits, u = 30 ... 430 m;
- the slope below it, 0.67 (34 degrees), about 800 m long down to the valley floor at ~1300 m;
- the Crowsnest valley floor, ~1 km wide (u = 1100 ... 2100 m), almost flat;
- the opposite hillside rising eastwards at 0.36 (20 degrees), 0.25 from u = 3050 m on.

The kinks between the segments are rounded (softplus of width k). The slab: a plate on the
face, thickness t = T sin^2(pi xi) (xi = 0 at its head, 1 at its toe, along u) times a lateral
taper (1 at the centre line, smoothstep to 0 across its sides, half thickness at |v| = 500 m),
T = 150 m. The plate straddles the face: the pre-event DEM is the face + t/2 (the bulge of the
mountain that fell), the rupture the face - t/2 (the scar), so neither surface has a cliff or
a reverse slope and the raster volume is T/2 x 400 m x 1000 m = 30e6 m3.
"""

import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "common"))
from terrain import Grid, report, smoothstep, to_crs, write_geotiff  # noqa: E402

EPSG = 32611
SUMMIT_LONLAT = (-114.4122, 49.5769)
PIXEL = 10.0
NX, NY = 500, 320            # 5 km x 3.2 km
WEST_OF_SUMMIT = 400.0       # m from the grid's west edge to the summit
SOUTH_OF_SUMMIT = 900.0      # m from the grid's south edge to the summit (the flow spreads
                             # along the valley, NNW-SSE, and runs ENE: room to the N and E)

FLOW_AZIMUTH = 70.0          # degrees from north: the slide's direction, roughly ENE
SUMMIT = 2200.0              # m a.s.l., highest point of the face (v = 0)
RIDGE_DROP = 120.0           # m lower at |v| = 1500 m along the ridge
VALLEY_TILT = 0.004          # the valley floor rises towards the NNW (+v) by this slope

# Profile along u: initial slope, then (u_knot, new slope, rounding width k).
SLOPE_WEST = 0.45
KNOTS = [
    (0.0, -1.14, 30.0),      # summit ridge -> east face (slab zone)
    (440.0, -0.67, 50.0),    # -> slope below the slab
    (1100.0, -0.005, 70.0),  # -> valley floor
    (2100.0, 0.36, 70.0),    # -> opposite hillside
    (3050.0, 0.25, 150.0),   # hillside easing off
]

FLOOR = (1100.0, 2100.0)     # u of the valley floor's edges (the third and fourth knots)

# The slab.
HEAD, TOE = 30.0, 430.0      # u of its head and toe, m (t = 0 there)
HALF_WIDTH = 500.0           # |v| of half thickness, m
TAPER = 250.0                # width of the lateral taper (smoothstep), m
T_MAX = 150.0                # largest (vertical) thickness, m


def softplus(x):
    return x + math.log1p(math.exp(-x)) if x > 0 else math.log1p(math.exp(x))


def profile_raw(u):
    z = SLOPE_WEST * u
    slope = SLOPE_WEST
    for uk, s, k in KNOTS:
        z += (s - slope) * k * softplus((u - uk) / k)
        slope = s
    return z


# Shift so that the highest point of the profile is SUMMIT (searched on a 1 m grid near u = 0).
PROFILE_SHIFT = SUMMIT - max(profile_raw(0.5 * i) for i in range(-400, 401))


def mountain_weight(u):
    """1 on the mountain, 0 from the foot of the slope below the slab on (ridge drop applies)."""
    return 1.0 - smoothstep(500.0, 1100.0, u)


def face(u, v):
    """The terrain without the slab (= the rupture surface under it)."""
    z = profile_raw(u) + PROFILE_SHIFT
    z -= mountain_weight(u) * RIDGE_DROP * (v / 1500.0) ** 2
    z += VALLEY_TILT * v
    return z


def thickness(u, v):
    if not HEAD < u < TOE:
        return 0.0
    xi = (u - HEAD) / (TOE - HEAD)
    lateral = 1.0 - smoothstep(HALF_WIDTH - TAPER / 2, HALF_WIDTH + TAPER / 2, abs(v))
    return T_MAX * math.sin(math.pi * xi) ** 2 * lateral


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    # the output folder: data/ beside this file, or the first argument
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "data")
    xs, ys = to_crs(SUMMIT_LONLAT[0], SUMMIT_LONLAT[1], EPSG)
    west = round((xs - WEST_OF_SUMMIT) / PIXEL) * PIXEL
    south = round((ys - SOUTH_OF_SUMMIT) / PIXEL) * PIXEL
    grid = Grid(west, south, NX, NY, PIXEL)
    a = math.radians(FLOW_AZIMUTH)
    eu = (math.sin(a), math.cos(a))      # (east, north) of u
    ev = (-math.cos(a), math.sin(a))     # of v

    def uv(x, y):
        dx, dy = x - xs, y - ys
        return dx * eu[0] + dy * eu[1], dx * ev[0] + dy * ev[1]

    def dem(x, y):
        u, v = uv(x, y)
        return face(u, v) + thickness(u, v) / 2

    def rupture(x, y):
        # Data everywhere: the slab's base under it, the DEM itself elsewhere (t = 0: not in the
        # body, docs/gis.md). A rupture raster with nodata around the slab fails `frana prepare`
        # at spacings whose nodes are not pixel centres (h = 25 m here): GDAL's bilinear
        # resampling to the node grid skips nodata pixels, so a node at the edge of the data
        # gets a rupture interpolated from the pixels on one side only, up to 2.25 m above the
        # DEM on this slope ("the rupture surface is above the DEM at 5 nodes").
        u, v = uv(x, y)
        return face(u, v) - thickness(u, v) / 2
    dem_values = grid.sample(dem)
    rup_values = grid.sample(rupture)
    thick = [[d - r for d, r in zip(drow, rrow)] for drow, rrow in zip(dem_values, rup_values)]
    volume = grid.integral(thick)
    cells = sum(1 for row in thick for t in row if t > 0.005)
    tmax = max(t for row in thick for t in row)
    write_geotiff(os.path.join(out, "dem.tif"), grid, dem_values, EPSG)
    write_geotiff(os.path.join(out, "rupture.tif"), grid, rup_values, EPSG)

    # Dimensions along the slide's centre line (v = 0) and of the slab.
    z = lambda u: face(u, 0.0) + thickness(u, 0.0) / 2  # noqa: E731
    us = [0.5 * i for i in range(-1400, 7000)]
    u_top = max(us, key=z)
    mid = (HEAD + TOE) / 2
    dip = math.degrees(math.atan((face(HEAD, 0) - face(TOE, 0)) / (TOE - HEAD)))
    s_below = math.hypot(FLOOR[0] - TOE, face(TOE, 0) - face(FLOOR[0], 0))
    elevations = [v for row in dem_values for v in row]
    report([
        f"grid: {NX} x {NY} pixels of {PIXEL:g} m, EPSG:{EPSG}, west {west:.0f}, south "
        f"{south:.0f}, east {west + NX * PIXEL:.0f}, north {south + NY * PIXEL:.0f}",
        f"summit (49.5769 N, 114.4122 W): x = {xs:.1f}, y = {ys:.1f}; flow azimuth "
        f"{FLOW_AZIMUTH:g} deg",
        f"DEM elevations: {min(elevations):.1f} .. {max(elevations):.1f} m; on the centre line: "
        f"top {z(u_top):.1f} m at u = {u_top:.0f} m, slab head {z(HEAD):.1f} m, toe "
        f"{z(TOE):.1f} m (vertical extent {z(HEAD) - z(TOE):.1f} m), valley floor "
        f"{z(FLOOR[0]):.1f} .. {z(FLOOR[1]):.1f} m (u = {FLOOR[0]:g} .. {FLOOR[1]:g} m), opposite "
        f"hillside {z(FLOOR[1] + 333):.1f} m at u = {FLOOR[1] + 333:g} m",
        f"face under the slab dips {dip:.1f} deg; slope below the slab: {s_below:.0f} m long, "
        f"{math.degrees(math.atan((face(TOE, 0) - face(FLOOR[0], 0)) / (FLOOR[0] - TOE))):.1f} deg",
        f"slab: u = {HEAD:g} .. {TOE:g} m ({TOE - HEAD:g} m in plan), half thickness at |v| = "
        f"{HALF_WIDTH:g} m, largest thickness {tmax:.1f} m vertical (at u = {mid:g} m), about "
        f"{T_MAX * math.cos(math.radians(dip)):.0f} m normal to the face",
        f"slab raster volume: {volume:.4e} m3 over {cells} pixels "
        f"({100 * (volume / 30e6 - 1):+.2f} % vs 30e6 m3)",
        f"files: {os.path.getsize(os.path.join(out, 'dem.tif'))} B data/dem.tif, "
        f"{os.path.getsize(os.path.join(out, 'rupture.tif'))} B data/rupture.tif",
    ])


if __name__ == "__main__":
    main()
