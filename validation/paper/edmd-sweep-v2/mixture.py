#!/usr/bin/env python3
"""Where the flow of the original disks comes from, in the pure system and at r = 0.4,
chi = 0.4, on both engines: for each of the four sets of realizations (Box2D from
../crosscheck-headline, the event-driven engine at the default TC time from pure-tc1e-6 and
mixed-tc1e-6), the medians over its realizations of

* Q and Q_tilde [1/s] (results.csv);
* the flowing rate [1/s]: exits of original disks per second over the exit-to-exit intervals of
  original disks shorter than 1 s (clogsim_data.flowing_rate);
* the clogged share: the time in clogs of at least 1 s (clogsim_data.clog_intervals, the one
  still running at the end of the run included) over the duration of the run;
* the clogs of at least 1 s per run, and the share of them that broke under the kicks (an exit
  ended them, not the 5 s rule);
* the arches removed per run (results.csv); how many of them let original disks out before
  the next removal, how many failed to (the next removal came first), and how many originals
  left per removal that let them out, until the next removal (clogsim_data.removal_outcomes);
  the removals after which no disk of either species left; the added disks per removed arch
  (results.csv);

then, per engine, Mann-Whitney's U test between the pure and the mixed set on each per-run
figure (tools/py/crosscheck.py's mann_whitney: exact, ties included). Descriptive: the flowing
rate and the clogged share are not factors of Q_tilde (the time outside clogs of 1 s holds the
refills after removals and shorter stops too, so their product overshoots it, by 1.6 times on
Box2D).
usage: /usr/bin/python3 mixture.py [--box2d DIR] [--pure DIR] [--mixed DIR]"""
import argparse
import math
import os
import statistics as st
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "tools", "py"))
import clogsim_data as cd  # noqa: E402
import crosscheck  # noqa: E402

FIGURES = [  # (name, unit, per-run function)
    ("Q", "1/s", lambda run: run.Q),
    ("Q_tilde", "1/s", lambda run: run.Q_tilde),
    ("flowing rate", "1/s", lambda run: cd.flowing_rate(run.folder)),
    ("clogged share", "", lambda run: clogged_share(run)),
    ("clogs >= 1 s per run", "", lambda run: cd.long_clogs(run.folder)[0]),
    ("of them broken by the kicks", "", lambda run: cd.broken_share(run.folder)),
    ("arches removed per run", "", lambda run: run.arches_removed),
    ("of them let originals out", "",
     lambda run: cd.removal_outcomes(run.folder, "original")[0]),
    ("of them failed (no original out before the next)", "",
     lambda run: cd.removal_outcomes(run.folder, "original")[1]),
    ("original exits per removal that let them out", "",
     lambda run: cd.removal_outcomes(run.folder, "original")[2]),
    ("removals failed for either species", "",
     lambda run: cd.removal_outcomes(run.folder)[1]),
    ("added disks per removed arch", "", lambda run: run.added_per_arch),
]


def clogged_share(run):
    duration = float(cd.read_summary(run.folder)["duration"])
    return sum(n for n, _ in cd.clog_intervals(run.folder) if n >= 1.0) / duration


def runs_of(folder, engine, chi):
    try:
        runs = [r for r in cd.load_sweep(folder) if r.engine == engine and r.chi == chi]
    except cd.DataError as e:
        sys.exit(f"mixture.py: {e}")
    lacking = [r.realization for r in runs if not r.has_exits()]
    if lacking:
        sys.exit(f"mixture.py: {folder}: realizations {lacking} lack their egress.csv")
    if not runs:
        sys.exit(f"mixture.py: {folder} has no finished {engine} run at chi = {chi:g}")
    return runs


def values(runs, f):
    out = [float(f(run)) for run in runs]
    return [v for v in out if not math.isnan(v)]


def fmt(v):
    return f"{v:.3f}" if abs(v) < 100 else f"{v:.0f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--box2d", default=os.path.join(HERE, "..", "crosscheck-headline"))
    ap.add_argument("--pure", default=os.path.join(HERE, "pure-tc1e-6"))
    ap.add_argument("--mixed", default=os.path.join(HERE, "mixed-tc1e-6"))
    a = ap.parse_args()
    sets = {
        ("box2d", 0.0): runs_of(a.box2d, "box2d", 0.0),
        ("box2d", 0.4): runs_of(a.box2d, "box2d", 0.4),
        ("edmd", 0.0): runs_of(a.pure, "edmd", 0.0),
        ("edmd", 0.4): runs_of(a.mixed, "edmd", 0.4),
    }
    head = " | ".join(f"{e} chi = {c:g} ({len(runs)})" for (e, c), runs in sets.items())
    print(f"| median per run | {head} | MW p Box2D pure / mixed | MW p EDMD pure / mixed |")
    print("|---" * 7 + "|")
    for name, unit, f in FIGURES:
        per_set = {k: values(runs, f) for k, runs in sets.items()}
        medians = " | ".join(fmt(st.median(v)) if v else "-" for v in per_set.values())
        tests = []
        for engine in ("box2d", "edmd"):
            x, y = per_set[(engine, 0.0)], per_set[(engine, 0.4)]
            tests.append(f"{crosscheck.mann_whitney(x, y).pvalue:.2g}" if x and y else "-")
        label = f"{name} [{unit}]" if unit else name
        print(f"| {label} | {medians} | {tests[0]} | {tests[1]} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
