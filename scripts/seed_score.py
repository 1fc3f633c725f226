#!/usr/bin/env python3
"""The tuning score of docs/results.md for `hplsv eval --json` files: over every set, hplsv's
mean cut % + 100 × (mean length vs the oracle − 1), one cut point per per cent of length
(lower is better); with its mean expansions vs the oracle and mean plan ms beside it.

Usage: seed_score.py FILE.json... (each from `hplsv eval --planners oracle,hplsv --json FILE`).
"""
import json
import sys


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    print("| file | sets | mean cut % | mean length vs oracle | score | expansions vs oracle | plan ms |")
    print("|---|---|---|---|---|---|---|")
    for f in sys.argv[1:]:
        rows = [r for r in json.load(open(f)) if r["planner"] == "hplsv"]
        lens = [r["length_vs_oracle"] for r in rows if r["length_vs_oracle"] is not None]
        exps = [r["expanded_vs_oracle"] for r in rows if r["expanded_vs_oracle"] is not None]
        if not rows or not lens:
            raise SystemExit(f"{f}: no hplsv rows with the oracle beside them")
        cut = sum(r["cut_pct"] for r in rows) / len(rows)
        length = sum(lens) / len(lens)
        ms = sum(r["mean_ms"] for r in rows) / len(rows)
        print(
            f"| {f} | {len(rows)} | {cut:.2f} | {length:.3f} | {cut + 100 * (length - 1):.2f} "
            f"| {sum(exps) / len(exps):.2f} | {ms:.1f} |"
        )


if __name__ == "__main__":
    main()
