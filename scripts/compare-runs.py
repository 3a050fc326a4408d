#!/usr/bin/env python3
"""Compares two sets of run outputs (scripts/regression-runs.sh) to the bit: every cell of
probes.csv, every column of steps.csv but the timings (t_*), and the volumes of summary.json
(volume_start, volume_end, outflow). Prints one line per case; exits 1 if any differs."""
import csv
import json
import sys
from pathlib import Path

VOLUME_KEYS = ("volume_start", "volume_end", "outflow", "steps", "end_time", "nodes_max")


def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def compare_csv(a, b, skip_timings):
    ra, rb = rows(a), rows(b)
    if ra[0] != rb[0]:
        return f"{a.name}: header differs"
    keep = [i for i, name in enumerate(ra[0]) if not (skip_timings and name.startswith("t_"))]
    if len(ra) != len(rb):
        return f"{a.name}: {len(ra) - 1} against {len(rb) - 1} rows"
    for n, (x, y) in enumerate(zip(ra[1:], rb[1:]), start=1):
        for i in keep:
            if x[i] != y[i]:
                return f"{a.name}: row {n}, column {ra[0][i]}: {x[i]} against {y[i]}"
    return None


def main():
    if len(sys.argv) != 3:
        print("usage: compare-runs.py OUT_A OUT_B", file=sys.stderr)
        return 2
    a_root, b_root = Path(sys.argv[1]), Path(sys.argv[2])
    failed = False
    cases = sorted(p.name for p in a_root.iterdir() if (p / "summary.json").exists())
    for case in cases:
        a, b = a_root / case, b_root / case
        if not (b / "summary.json").exists():
            print(f"{case}: missing in {b_root}")
            failed = True
            continue
        problems = []
        for name, skip in (("probes.csv", False), ("steps.csv", True)):
            p = compare_csv(a / name, b / name, skip)
            if p:
                problems.append(p)
        sa, sb = json.loads((a / "summary.json").read_text()), json.loads((b / "summary.json").read_text())
        for key in VOLUME_KEYS:
            if sa.get(key) != sb.get(key):
                problems.append(f"summary.json {key}: {sa.get(key)} against {sb.get(key)}")
        steps = len(rows(a / "steps.csv")) - 1
        print(f"{case}: {'identical' if not problems else 'DIFFERS'} ({steps} steps)"
              + "".join(f"\n  {p}" for p in problems))
        failed |= bool(problems)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
