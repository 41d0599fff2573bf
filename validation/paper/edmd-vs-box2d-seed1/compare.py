#!/usr/bin/env python3
"""Side by side: the event-driven and the Box2D run of the same realization (pure system, seed 1).

Usage: python3 compare.py [RUN_DIR ...]   (default: the edmd/ and box2d/ folders next to this file)
Prints, per run: Q, arches removed, the gaps between consecutive exits of original disks, how many
of the gaps of at least 1 s ended before the 5 s removal (an arch that broke by itself, under the
kicks), the flow rate while grains flow (exits per second of the gaps shorter than 1 s), the median gap and the
survival function P(dt >= tau) of the gaps.
"""
import csv
import json
import os
import statistics
import sys


def exit_times(run):
    with open(os.path.join(run, "egress.csv")) as f:
        return [float(r["t"]) for r in csv.DictReader(f) if r["species"] == "original"]


def main(runs):
    taus = (0.5, 1, 2, 3, 4, 5)
    print("| run | engine | Q [1/s] | arches removed | gaps | gaps >= 1 s | of these < 5 s | "
          "flowing rate [1/s] | median gap [s] | "
          + " | ".join(f"P(dt >= {t:g} s)" for t in taus) + " | wall [s] |")
    print("|" + "---|" * (10 + len(taus)))
    for run in runs:
        with open(os.path.join(run, "summary.json")) as f:
            s = json.load(f)
        t = exit_times(run)
        gaps = [b - a for a, b in zip(t, t[1:])]
        long_gaps = [g for g in gaps if g >= 1.0]
        broke = [g for g in long_gaps if g < 5.0]
        short = [g for g in gaps if g < 1.0]
        flowing = len(short) / sum(short) if short else float("nan")
        surv = [sum(g >= tau for g in gaps) / len(gaps) for tau in taus]
        print(f"| {os.path.basename(os.path.normpath(run))} | {s['engine']} | {s['Q']:.3f} | "
              f"{s['arches_removed']} | {len(gaps)} | {len(long_gaps)} | {len(broke)} | "
              f"{flowing:.1f} | {statistics.median(gaps):.4f} | "
              + " | ".join(f"{p:.4f}" for p in surv) + f" | {s['wall_seconds']:.0f} |")


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    main(sys.argv[1:] or [os.path.join(here, "edmd"), os.path.join(here, "box2d")])
