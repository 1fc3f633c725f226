#!/usr/bin/env python3
"""Merges `hplsv eval --json` outputs into the tables of docs/results.md.

Usage: results_table.py MODEL.json [LABEL=OTHER.json ...]
The first file gives every planner's rows (astar, proxemic, oracle, hplsv with the shipped
model); each further file adds its hplsv rows under LABEL, e.g. the zone-reading ablation.
Prints one Markdown table, the planners of each set together.
"""
import json
import sys
from pathlib import Path


def load(path, rename=None):
    rows = json.loads(Path(path).read_text())
    if rename:
        rows = [dict(r, planner=rename) for r in rows if r["planner"] == "hplsv"]
    return rows


def fmt(x, digits):
    if x is None or x != x:  # NaN
        return "–"
    return f"{x:.{digits}f}"


def main(argv):
    if len(argv) < 2:
        sys.exit("usage: results_table.py MODEL.json [LABEL=OTHER.json ...]")
    rows = load(argv[1])
    for extra in argv[2:]:
        label, _, path = extra.partition("=")
        rows += load(path, label)
    order = ["astar", "proxemic", "oracle", "hplsv"]
    sets = list(dict.fromkeys(r["set"] for r in rows))
    print("| set | planner | cases | found % | cut % | length vs oracle | length vs astar"
          " | missed vs oracle | expansions vs oracle | plan ms |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for s in sets:
        mine = [r for r in rows if r["set"] == s]
        mine.sort(key=lambda r: (order.index(r["planner"]) if r["planner"] in order else 9))
        for r in mine:
            print(f"| {s} | {r['planner']} | {r['cases']} | {fmt(r['found_pct'], 1)}"
                  f" | {fmt(r['cut_pct'], 1)} | {fmt(r['length_vs_oracle'], 3)}"
                  f" | {fmt(r['length_vs_astar'], 3)} | {r['missed_vs_oracle']}"
                  f" | {fmt(r['expanded_vs_oracle'], 2)} | {fmt(r['mean_ms'], 2)} |")


if __name__ == "__main__":
    main(sys.argv)
