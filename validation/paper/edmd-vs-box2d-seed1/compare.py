#!/usr/bin/env python3
"""Side by side: the event-driven and the Box2D run of the same realization (pure system, seed 1).

Usage: python3 compare.py [RUN_DIR ...]   (default: the edmd/ and box2d/ folders next to this file)
Prints, per run: Q, arches removed, the gaps between consecutive exits of original disks (cut
where the 5 s clog rule fired: tools/py/clogsim_data.py), the clogs of at least 1 s and how many
of them ended by an exit before the rule fired (an arch that broke by itself, under the kicks),
the flow rate while grains flow (exits per second over the exit-to-exit intervals shorter than
1 s, which leaves out the refill after a removal), the median gap
and the survival function P(dt >= tau) of the gaps.

A clog is an interval of the clog clock: between consecutive instants among the exits (of either
species) and the firings of the clog rule. (Gaps between original exits, counted as clogs
before, merged clogs removed in a row, and in a mixed run held added exits.)
"""
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "tools", "py"))
import clogsim_data as cd  # noqa: E402


def main(runs):
    taus = (0.5, 1, 2, 3, 4, 5)
    print("| run | engine | Q [1/s] | arches removed | gaps | clogs >= 1 s | of these broken | "
          "flowing rate [1/s] | median gap [s] | "
          + " | ".join(f"P(dt >= {t:g} s)" for t in taus) + " | wall [s] |")
    print("|" + "---|" * (10 + len(taus)))
    for run in runs:
        with open(os.path.join(run, "summary.json")) as f:
            s = json.load(f)
        gaps = list(cd.original_gaps(run))
        n_long, n_broke = cd.long_clogs(run)
        flowing = cd.flowing_rate(run)
        surv = [sum(g >= tau for g in gaps) / len(gaps) for tau in taus]
        print(f"| {os.path.basename(os.path.normpath(run))} | {s['engine']} | {s['Q']:.3f} | "
              f"{s['arches_removed']} | {len(gaps)} | {n_long} | {n_broke} | "
              f"{flowing:.1f} | {statistics.median(gaps):.4f} | "
              + " | ".join(f"{p:.4f}" for p in surv) + f" | {s['wall_seconds']:.0f} |")


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    main(sys.argv[1:] or [os.path.join(here, "edmd"), os.path.join(here, "box2d")])
