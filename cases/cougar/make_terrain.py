#!/usr/bin/env python3
"""Writes data/dem.tif and data/rupture.tif of the Cougar 7 case: python3 cases/cougar/make_terrain.py.

An IDEALISED reconstruction from published dimensions, not a survey (README.md): a waste dump
100 m high with its face at the 37.5 deg angle of repose, on a hillside that flattens into a
valley bottom, and a smooth slab of about 2e5 m3 off the dump face (the failing mass).

Coordinates: EPSG:32611 (UTM 11N). The dump crest's centre is at about 50.06 N, 114.86 W
(approximate: the Greenhills mine, north-east of Elkford, BC). The flow runs west (-x), down
the long axis of the 1.2 km x 0.8 km raster. In the formulas, s is the horizontal distance
from the crest along the flow (positive downslope, s = x_crest - x) and y the distance across
it (y - y_crest).

- Natural ground g(s, y): a slope of 22 deg under the dump and just below it, easing to 14 deg
  over s = 150-350 m and to 2 deg over s = 350-750 m (the valley bottom), plus a shallow swale
  across the flow (12 m higher at the raster's sides, y = +-400 m).
- Dump: a flat platform at the crest elevation z_c, a front face at 37.5 deg (z_c - s tan 37.5)
  and side faces at 37.5 deg beyond |y| = 200 m, laid on the ground with a rounded maximum;
  z_c makes the front face 100 m high at its toe on the centre line (the toe at s = 130 m).
  The crest, the toe and the corners are rounded over a few metres (log-sum-exp): no kinks.
- Failing mass: vertical thickness t = D q^2 (3 - 2 q) with q = 1 - r^2 and
  r^2 = ((s - s_c) / a)^2 + (y / b)^2 (a smoothstep of a paraboloid: zero thickness and zero
  slope at its rim, no cliff), from s = -20 m (on the platform, behind the crest) to s = 135 m
  (at the toe) and 220 m across, D = 15 m. Its mean over the ellipse is D / 2, so the volume is
  about D / 2 pi a b. The rupture raster is dem - t where t > 0, nodata elsewhere.

Standard library only, with GDAL's command-line tools (cases/common/terrain.py).
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "common"))
from terrain import Grid, report, smooth_max, smoothstep, to_crs, write_geotiff  # noqa: E402

EPSG = 32611
CREST_LONLAT = (-114.86, 50.06)  # approximate (README.md)
PIXEL = 2.5                      # m
S_BEHIND, S_AHEAD = 250.0, 950.0  # raster extent along the flow from the crest, m
HALF_WIDTH = 400.0               # raster half-width across the flow, m

# Natural ground.
Z_REF = 1720.0                   # ground elevation under the crest, on the centre line, m (nominal)
SLOPE_UPPER, SLOPE_MID, SLOPE_VALLEY = 22.0, 14.0, 2.0  # deg
EASE_1, EASE_2 = (150.0, 350.0), (350.0, 750.0)          # s ranges of the two easings, m
SWALE = 12.0                     # rise of the ground at |y| = HALF_WIDTH, m

# Dump.
FACE = 37.5                      # deg, angle of repose
DUMP_HEIGHT = 100.0              # front face, crest to toe on the centre line, m
DUMP_HALF_WIDTH = 200.0          # half-width of the platform, m
ROUND_CREST, ROUND_TOE = 2.0, 3.0  # rounding widths of the log-sum-exp, m

# Failing mass.
SLAB_S0, SLAB_S1 = -20.0, 135.0  # upslope and downslope ends, along the flow, m
SLAB_HALF_WIDTH = 110.0          # m
SLAB_DEPTH = 15.0                # greatest vertical thickness, m

TAN_FACE = math.tan(math.radians(FACE))
STEP = 0.5                       # integration step of the ground profile, m


def slope_deg(s):
    """Natural slope along the flow at s, degrees."""
    return (SLOPE_UPPER - (SLOPE_UPPER - SLOPE_MID) * smoothstep(*EASE_1, s)
            - (SLOPE_MID - SLOPE_VALLEY) * smoothstep(*EASE_2, s))


def profile_table():
    """Ground elevation on the centre line, every STEP from -S_BEHIND - 10 to S_AHEAD + 10 m
    (trapezoidal integral of -tan(slope) from s = 0, where it is Z_REF)."""
    s0 = -S_BEHIND - 10.0
    n = int(round((S_AHEAD + S_BEHIND + 20.0) / STEP))
    ss = [s0 + k * STEP for k in range(n + 1)]
    dz = [-math.tan(math.radians(slope_deg(s))) for s in ss]
    z = [0.0]
    for k in range(n):
        z.append(z[-1] + 0.5 * (dz[k] + dz[k + 1]) * STEP)
    k0 = int(round(-s0 / STEP))
    return s0, [v - z[k0] + Z_REF for v in z]


S0, PROFILE = profile_table()


def ground(s, y):
    f = (s - S0) / STEP
    k = min(len(PROFILE) - 2, max(0, int(f)))
    w = f - k
    return (1.0 - w) * PROFILE[k] + w * PROFILE[k + 1] + SWALE * (y / HALF_WIDTH) ** 2


S_TOE = DUMP_HEIGHT / TAN_FACE
Z_CREST = ground(S_TOE, 0.0) + DUMP_HEIGHT


def smooth_min(a, b, k):
    return -smooth_max(-a, -b, k)


def dump_top(s, y):
    """The dump's surface where it stands above the ground: platform, front and side faces."""
    front = Z_CREST - TAN_FACE * s
    side = Z_CREST - TAN_FACE * (abs(y) - DUMP_HALF_WIDTH)
    return smooth_min(smooth_min(Z_CREST, front, ROUND_CREST), side, ROUND_CREST)


def terrain(s, y):
    return smooth_max(ground(s, y), dump_top(s, y), ROUND_TOE)


SLAB_SC = 0.5 * (SLAB_S0 + SLAB_S1)
SLAB_A = 0.5 * (SLAB_S1 - SLAB_S0)


def thickness(s, y):
    r2 = ((s - SLAB_SC) / SLAB_A) ** 2 + (y / SLAB_HALF_WIDTH) ** 2
    if r2 >= 1.0:
        return 0.0
    q = 1.0 - r2
    return SLAB_DEPTH * q * q * (3.0 - 2.0 * q)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    # the output folder: data/ beside this file, or the first argument
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "data")
    xc, yc = to_crs(*CREST_LONLAT, EPSG)
    # The crest near the raster's east end, centred across. The pixel centres are on whole
    # multiples of the pixel (the corner half a pixel off a whole 10 m): the nodes of a
    # spacing that is a multiple of it, from an AOI corner on such a multiple, fall on pixel
    # centres, and the rupture's value there is its pixel's, also at its nodata rim (GDAL's
    # bilinear resampling averages only the valid pixels there, which on the curved dump face
    # put the rupture up to 1 m above the DEM at nodes between pixel centres).
    west = 10.0 * math.floor((xc - S_AHEAD) / 10.0) - PIXEL / 2
    south = 10.0 * math.floor((yc - HALF_WIDTH) / 10.0) - PIXEL / 2
    nx = int(round((S_AHEAD + S_BEHIND) / PIXEL))
    ny = int(round(2 * HALF_WIDTH / PIXEL))
    grid = Grid(west, south, nx, ny, PIXEL)

    def local(x, y):
        return xc - x, y - yc

    dem = grid.sample(lambda x, y: terrain(*local(x, y)))
    t = grid.sample(lambda x, y: thickness(*local(x, y)))
    rupture = [[z - d if d > 0 else None for z, d in zip(zr, dr)] for zr, dr in zip(dem, t)]
    dump = grid.sample(lambda x, y: terrain(*local(x, y)) - ground(*local(x, y)))

    write_geotiff(os.path.join(out, "dem.tif"), grid, dem, EPSG)
    write_geotiff(os.path.join(out, "rupture.tif"), grid, rupture, EPSG)

    volume = grid.integral([[v if v > 0 else None for v in row] for row in t])
    cells = sum(1 for row in t for v in row if v > 0)
    analytic = 0.5 * SLAB_DEPTH * math.pi * SLAB_A * SLAB_HALF_WIDTH
    valley = ground(S_AHEAD, 0.0)
    zs = [z for row in dem for z in row]
    report([
        f"crest (lon, lat) = {CREST_LONLAT} -> EPSG:{EPSG} ({xc:.1f}, {yc:.1f}); flow towards -x (west)",
        f"raster: {nx} x {ny} pixels of {PIXEL} m, west {west:.2f}, south {south:.2f}, "
        f"{nx * PIXEL:.0f} m x {ny * PIXEL:.0f} m; elevations {min(zs):.1f} to {max(zs):.1f} m",
        f"dump: crest {Z_CREST:.1f} m, front face {FACE} deg, {DUMP_HEIGHT:.0f} m high (toe at "
        f"s = {S_TOE:.1f} m, {ground(S_TOE, 0):.1f} m), platform {2 * DUMP_HALF_WIDTH:.0f} m wide; "
        f"dump fill volume {grid.integral(dump):.3e} m3",
        f"natural slope {SLOPE_UPPER}/{SLOPE_MID}/{SLOPE_VALLEY} deg; valley at s = {S_AHEAD:.0f} m: "
        f"{valley:.1f} m ({Z_CREST - valley:.1f} m below the crest)",
        f"failing mass: s = {SLAB_S0:.0f} to {SLAB_S1:.0f} m, {2 * SLAB_HALF_WIDTH:.0f} m across, "
        f"greatest thickness {SLAB_DEPTH} m (vertical), plan area {cells * PIXEL ** 2:.0f} m2",
        f"failing mass volume: raster {volume:.4e} m3 (analytic D/2 pi a b = {analytic:.4e} m3; "
        f"target 2e5 m3: {100 * (volume / 2e5 - 1):+.2f} %)",
    ])


if __name__ == "__main__":
    main()
