#!/usr/bin/env python3
"""Prints docs/results.md's tables from the JSON files scripts/results.sh writes.

Usage: results_summary.py DIR. DIR holds F<seed>.json (every planner, shipped defaults; seeds
201-203 and 104), M<seed>.json (mixed-v2), V<seed>.json (mixed-v1, 201-202), abl<seed>.json (the
zone-reading ablation) and K201.json (h_s off: k_thresh 1).
"""
import json
import sys
from pathlib import Path

SEEDS = [201, 202, 203]


def scenario(name):
    for s in ("groups", "walkers"):
        if name.startswith(s):
            return s
    return "queue"


def load(d, stem):
    p = Path(d) / f"{stem}.json"
    return json.loads(p.read_text()) if p.exists() else []


def rows_of(rows, planner):
    return {r["set"]: r for r in rows if r["planner"] == planner}


def mean(xs):
    xs = [x for x in xs if x is not None and x == x]
    return sum(xs) / len(xs) if xs else float("nan")


def table(head, rows):
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(r) + " |")
    print()


def full(rows, extra, keep):
    """Every planner's row of the sets `keep` accepts, the planners of a set together."""
    order = ["astar", "proxemic", "oracle", "hplsv"]
    rows = rows + extra
    out = []
    for s in dict.fromkeys(r["set"] for r in rows):
        if not keep(s):
            continue
        mine = sorted((r for r in rows if r["set"] == s),
                      key=lambda r: order.index(r["planner"]) if r["planner"] in order else 9)
        for r in mine:
            f = lambda x, d: "–" if x is None or x != x else f"{x:.{d}f}"
            out.append([s, r["planner"], str(r["cases"]), f(r["found_pct"], 1), f(r["cut_pct"], 1),
                        f(r["length_vs_oracle"], 3), f(r["length_vs_astar"], 3),
                        str(r["missed_vs_oracle"]), f(r["expanded_vs_oracle"], 2),
                        f(r["mean_ms"], 2)])
    table(["set", "planner", "cases", "found %", "cut %", "length vs oracle", "length vs astar",
           "missed vs oracle", "expansions vs oracle", "plan ms"], out)


def relabel(rows, label):
    return [dict(r, planner=label) for r in rows if r["planner"] == "hplsv"]


def main(d):
    F = {s: load(d, f"F{s}") for s in SEEDS + [104]}
    M = {s: load(d, f"M{s}") for s in SEEDS}
    V = {s: load(d, f"V{s}") for s in (201, 202)}
    A = {s: load(d, f"abl{s}") for s in SEEDS}

    print("## Per-scenario means (seeds 201-203; mixed-v1 201-202)\n")
    out = []
    for sc, n in (("queue", 17), ("groups", 6), ("walkers", 6)):
        variants = [("astar", F, "astar", SEEDS), ("proxemic", F, "proxemic", SEEDS),
                    ("per-scenario defaults", F, "hplsv", SEEDS),
                    ("mixed-v2 (one model, v3)", M, "hplsv", SEEDS),
                    ("mixed-v1 (one model, v2)", V, "hplsv", [201, 202])]
        for label, src, planner, seeds in variants:
            rs = [r for s in seeds for r in src[s]
                  if r["planner"] == planner and scenario(r["set"]) == sc]
            if not rs:
                continue
            over = sum(r["cut_pct"] > 2.0 for r in rs)
            missed = sum(r["missed_vs_oracle"] for r in rs)
            out.append([f"{sc} ({n} sets)", label, f"{seeds[0]}–{seeds[-1]}",
                        f"{mean(r['cut_pct'] for r in rs):.1f}", f"{over} of {len(rs)}",
                        f"{mean(r['length_vs_oracle'] for r in rs):.3f}",
                        "all" if missed == 0 else f"{missed} missed",
                        f"{mean(r['mean_ms'] for r in rs):.1f}",
                        f"{mean(r['expanded_vs_oracle'] for r in rs):.2f}"])
    table(["scenario's sets", "planner", "seeds", "mean cut %", "sets over 2 %",
           "mean length vs oracle", "found where the oracle found", "mean plan ms",
           "mean expansions vs oracle"], out)

    print("## Groups and walkers per set: cut % / length vs oracle (201; 202; 203)\n")
    out = []
    a203, p203 = rows_of(F[203], "astar"), rows_of(F[203], "proxemic")
    for s in a203:
        if scenario(s) == "queue":
            continue
        cell = lambda src: "; ".join(
            f"{rows_of(src[k], 'hplsv')[s]['cut_pct']:.1f} / "
            f"{rows_of(src[k], 'hplsv')[s]['length_vs_oracle']:.3f}" for k in SEEDS)
        out.append([s, f"{a203[s]['cut_pct']:.1f}",
                    f"{p203[s]['cut_pct']:.1f} / {p203[s]['length_vs_oracle']:.3f}",
                    cell(F), cell(M)])
    table(["set", "astar cut %", "proxemic cut % / length",
           "per-scenario defaults: cut % / length (201; 202; 203)",
           "mixed-v2: cut % / length (201; 202; 203)"], out)

    print("## Every planner on the group and walker sets, seed 203\n")
    full(F[203], relabel(M[203], "hplsv mixed-v2 (one model, three norms)"),
         lambda s: scenario(s) != "queue")

    print("## Every planner on the queue sets, seed 201\n")
    full(F[201], relabel(A[201], "ablation queue-v5-zone (reads the zone)"),
         lambda s: scenario(s) == "queue")

    print("## hplsv on the queue sets, every reporting seed (cut % / length vs oracle)\n")
    out = []
    h = {s: rows_of(F[s], "hplsv") for s in SEEDS + [104]}
    ab = {s: rows_of(A[s], "hplsv") for s in SEEDS}
    for s in h[201]:
        if scenario(s) != "queue":
            continue
        c = lambda r: f"{r['cut_pct']:.0f} % / {r['length_vs_oracle']:.3f}"
        worst = max((ab[k][s] for k in SEEDS if s in ab[k]),
                    key=lambda r: (r["cut_pct"], r["length_vs_oracle"]))
        out.append([s] + [c(h[k][s]) for k in SEEDS + [104]] + [c(worst)])
    table(["set", "seed 201", "seed 202", "seed 203", "seed 104", "ablation (reads the zone)"],
          out)
    nq = [h[k].get("nobody queueing") for k in SEEDS + [104]]
    print("nobody queueing, hplsv length vs astar (201, 202, 203, 104):",
          ", ".join(f"{r['length_vs_astar']:.3f}" for r in nq if r), "\n")

    print("## h_s on and off (seed 201, mean expansions)\n")
    K = rows_of(load(d, "K201"), "hplsv")
    on, orc = rows_of(F[201], "hplsv"), rows_of(F[201], "oracle")
    ast = rows_of(F[201], "astar")
    out = []
    for s in on:
        if scenario(s) != "queue" or s not in K:
            continue
        out.append([s, f"{on[s]['mean_expanded']:.0f}", f"{K[s]['mean_expanded']:.0f}",
                    f"{orc[s]['mean_expanded']:.0f}", f"{ast[s]['mean_expanded']:.0f}",
                    f"{on[s]['cut_pct']:.0f} / {K[s]['cut_pct']:.0f}"])
    table(["set", "expansions, h_s on", "expansions, h_s off", "oracle's", "astar's",
           "cut %, on / off"], out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: results_summary.py DIR")
    main(sys.argv[1])
