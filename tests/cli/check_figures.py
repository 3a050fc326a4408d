#!/usr/bin/env python3
"""Checks a run folder against a case's expected figures (cases/<event>/expected.toml).

  check_figures.py OUT EXPECTED_TOML

expected.toml holds [[figure]] tables: `name`, `file` (relative to OUT: summary.json or
post/metrics.json), `key` (a dotted path into it; an integer part indexes a list), `value`,
and `tolerance` (absolute, in the figure's unit) or `relative` (a fraction of value), with
`why` saying where the tolerance comes from. Prints one line per figure and exits 1 when any
figure is missing or outside its tolerance.
"""

import json
import math
import sys
import tomllib


def lookup(data, key):
    for part in key.split("."):
        data = data[int(part)] if isinstance(data, list) else data[part]
    return data


def main():
    out, expected = sys.argv[1], sys.argv[2]
    with open(expected, "rb") as f:
        figures = tomllib.load(f).get("figure", [])
    if not figures:
        print(f"{expected}: no [[figure]] tables")
        sys.exit(1)
    failed = 0
    for fig in figures:
        try:
            got = lookup(json.load(open(f"{out}/{fig['file']}")), fig["key"])
        except (KeyError, IndexError, OSError, ValueError) as e:
            print(f"FAIL: {fig['name']}: {fig['file']} {fig['key']}: not found ({e})")
            failed += 1
            continue
        bound = fig["tolerance"] if "tolerance" in fig else fig["relative"] * abs(fig["value"])
        good = got is not None and not math.isnan(got) and abs(got - fig["value"]) <= bound
        failed += not good
        print(f"{'ok  ' if good else 'FAIL'} {fig['name']}: {got} (expected {fig['value']}"
              f" +- {bound:g}: {fig.get('why', '')})")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
