#!/usr/bin/env python3
"""Plots the volume ledger of runs (docs/solver.md, "The volume ledger") with gnuplot: for one
material, the change of its volume (kept + flying + outflow) and the running sums of its solver
and remesh parts, over its volume at t = 0, against time, from each run's OUT/steps.csv.

Usage: python3 scripts/plot-ledger.py MATERIAL PNG LABEL=OUT [LABEL=OUT ...]
"""
import csv
import os
import subprocess
import sys
import tempfile


def ledger(out, material):
    """(time, change, solver, remesh) rows, each a fraction of the volume at t = 0."""
    path = os.path.join(out, "steps.csv")
    try:
        rows = list(csv.DictReader(open(path, newline="")))
    except OSError as e:
        sys.exit(f"plot-ledger: {path}: {e.strerror}")
    if not rows or f"solver.{material}" not in rows[0]:
        sys.exit(f"plot-ledger: {path}: no ledger columns for material '{material}' "
                 f"(solver.{material}, remesh.{material})")
    first = rows[0]
    start = (float(first[f"volume.{material}"]) - float(first[f"solver.{material}"])
             - float(first[f"remesh.{material}"]) + float(first[f"flying.{material}"])
             + float(first[f"outflow.{material}"]))
    solver = remesh = 0.0
    out_rows = []
    for r in rows:
        solver += float(r[f"solver.{material}"])
        remesh += float(r[f"remesh.{material}"])
        out_rows.append((float(r["time"]), (solver + remesh) / start, solver / start,
                         remesh / start))
    return out_rows


def main():
    if len(sys.argv) < 4 or any("=" not in a for a in sys.argv[3:]):
        sys.exit(__doc__.strip())
    material, png = sys.argv[1], sys.argv[2]
    runs = [a.split("=", 1) for a in sys.argv[3:]]
    with tempfile.TemporaryDirectory() as tmp:
        plots = []
        for k, (label, out) in enumerate(runs):
            data = os.path.join(tmp, f"{k}.dat")
            with open(data, "w") as f:
                for row in ledger(out, material):
                    f.write(" ".join(f"{x:.9g}" for x in row) + "\n")
            dash = k + 1
            plots += [f"'{data}' using 1:2 with lines lc rgb 'black' dt {dash} lw 2 title 'change, {label}'",
                      f"'{data}' using 1:3 with lines lc rgb '#1f77b4' dt {dash} lw 2 title 'solver, {label}'",
                      f"'{data}' using 1:4 with lines lc rgb '#d62728' dt {dash} lw 2 title 'remesh, {label}'"]
        script = "\n".join([
            "set terminal pngcairo size 900,560 font ',10'",
            f"set output '{png}'",
            f"set title 'volume ledger of {material}'",
            "set xlabel 't (s)'",
            "set ylabel 'volume change / volume at t = 0'",
            "set grid",
            "set key bottom left",
            "plot " + ", ".join(plots),
        ])
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
    print(f"plot-ledger: {png}")


if __name__ == "__main__":
    main()
