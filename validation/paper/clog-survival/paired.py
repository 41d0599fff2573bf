#!/usr/bin/env python3
"""The paired sensitivity table of validation/README.md ("The other collapse parameters"): each
on-edmd-SETTING.csv of FOLDER (default: edmd-pure-r1 beside this script) against the same
(arch, trial) rows of FOLDER/on-edmd-default.csv, with McNemar's exact test on the broken trials:
a trial and its default share the state and the kicks, so the test is on the discordant pairs (the
trials that broke in one and held in the other), two-sided binomial with p = 1/2.
usage: /usr/bin/python3 paired.py [FOLDER]"""
import csv
import os
import statistics as st
import sys

from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
D = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "edmd-pure-r1")
LABELS = [
    ("default", "defaults"),
    ("lift1e-2", "`lift_speed` = 1e-2 (x 10)"),
    ("wake1e-1", "`wake_speed` = 1e-1 (x 10)"),
    ("wake1e-3", "`wake_speed` = 1e-3 (/ 10)"),
    ("instant320", "`instant_collisions` = 320 (x 10)"),
    ("instant3", "`instant_collisions` = 3 (/ 10)"),
    ("itime1e-11", "`instant_time` = 1e-11 (x 10)"),
    ("itime1e-13", "`instant_time` = 1e-13 (/ 10)"),
    ("support1e-3", "`support_angle` = 1e-3 (x 10)"),
    ("support1e-5", "`support_angle` = 1e-5 (/ 10)"),
    ("gap1e-5", "`contact_gap` = 1e-5 (x 10)"),
    ("gap1e-7", "`contact_gap` = 1e-7 (/ 10)"),
    ("group26", "`sleep_group` = 26 (/ 10)"),
    ("repaired", "defaults, the engine with the lift repaired (88d95df; run by 833e172)"),
]


def load(name):
    return list(csv.DictReader(open(os.path.join(D, f"on-edmd-{name}.csv"))))


def key(row):
    return (row["arch"], row["trial"])


def broke(rows):
    return sum(r["outcome"] == "broke" for r in rows)


def main():
    defaults = {key(r): r for r in load("default")}
    print("| EDMD setting | trials (states x kick sequences) | broke | states that broke | "
          "the same trials at the defaults: broke | McNemar p | mean wall s per trial "
          "(defaults, same trials) | median drift of held arches [mm] |")
    print("|---|---|---|---|---|---|---|---|")
    for name, label in LABELS:
        if not os.path.exists(os.path.join(D, f"on-edmd-{name}.csv")):
            continue
        rows = load(name)
        ref = [defaults[key(r)] for r in rows]
        b, rb = broke(rows), broke(ref)
        states = sorted({int(r["arch"]) for r in rows if r["outcome"] == "broke"})
        only_here = sum(r["outcome"] == "broke" and q["outcome"] != "broke"
                        for r, q in zip(rows, ref))
        only_default = sum(q["outcome"] == "broke" and r["outcome"] != "broke"
                           for r, q in zip(rows, ref))
        discordant = only_here + only_default
        p = (stats.binomtest(min(only_here, only_default), discordant, 0.5).pvalue
             if discordant else 1.0)
        n_trials = len({r["trial"] for r in rows})
        n_states = len({r["arch"] for r in rows})
        wall = st.mean(float(r["wall_seconds"]) for r in rows)
        wall_ref = st.mean(float(r["wall_seconds"]) for r in ref)
        drift = st.median(float(r["drift"]) for r in rows if r["outcome"] == "held")
        print(f"| {label} | {len(rows)} ({n_states} x {n_trials}) | {b} | "
              f"{', '.join(map(str, states)) or '-'} | {rb} | "
              f"{'-' if name == 'default' else f'{p:.2g}'} | {wall:.1f} ({wall_ref:.1f}) | "
              f"{1e3 * drift:.3g} |")


if __name__ == "__main__":
    main()
