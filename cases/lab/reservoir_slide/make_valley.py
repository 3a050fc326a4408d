#!/usr/bin/env python3
"""Writes valley.obj, the sliding surface of the reservoir_slide case: python3 make_valley.py.

z(x, y) = g(y) + e(x), with g(y) = tan(theta) (sqrt(y^2 + r^2) - r), theta = 40 deg on the
slide's flank (y < 0) and 30 deg on the far flank (y > 0), and e(x) the same with 45 deg and
the distance beyond x in [0.35, 1.65] m: a valley without creases (its flanks and ends tend to
planes at those angles; the bottom and the corners are rounded over r = 0.08 m). The grid spans
x in [0, 2] m and y from rim to rim of the flanks at z = 0.35 m; triangles face up, into the
valley.
"""
import math

R = 0.08
TAN_SLIDE, TAN_FAR, TAN_END = (math.tan(math.radians(a)) for a in (40, 30, 45))
X0, X1 = 0.35, 1.65
RIM = 0.35
STEP = 0.025


def g(y):
    return (TAN_SLIDE if y < 0 else TAN_FAR) * (math.sqrt(y * y + R * R) - R)


def e(x):
    d = max(0.0, X0 - x, x - X1)
    return TAN_END * (math.sqrt(d * d + R * R) - R)


def main():
    y_lo = -math.sqrt((RIM / TAN_SLIDE + R) ** 2 - R * R)
    y_hi = math.sqrt((RIM / TAN_FAR + R) ** 2 - R * R)
    nx, ny = round(2.0 / STEP), round((y_hi - y_lo) / STEP)
    xs = [2.0 * i / nx for i in range(nx + 1)]
    ys = [y_lo + (y_hi - y_lo) * j / ny for j in range(ny + 1)]
    with open("valley.obj", "w") as f:
        f.write("# cases/lab/reservoir_slide: written by make_valley.py (see there)\n")
        for y in ys:
            for x in xs:
                f.write(f"v {x:.5f} {y:.5f} {g(y) + e(x):.5f}\n")
        for j in range(ny):
            for i in range(nx):
                a = j * (nx + 1) + i + 1
                b, c, d = a + 1, a + nx + 2, a + nx + 1
                f.write(f"f {a} {b} {c}\nf {a} {c} {d}\n")


if __name__ == "__main__":
    main()
