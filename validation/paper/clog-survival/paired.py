#!/usr/bin/env python3
"""The paired sensitivity tables of validation/README.md ("Sensitivity"): each
on-edmd-SETTING.csv of the FOLDERs (default: edmd-pure-r1 beside this script) against the same
(folder, arch, trial) rows of FOLDER/on-edmd-DEFAULTS.csv, with McNemar's exact test on the broken
trials: a trial and its default share the state and the kicks (checked: the same kick_seed), so
the test is on the discordant pairs (the trials that broke in one and held in the other),
two-sided binomial with p = 1/2. Fisher's exact test, which ignores the pairing, is printed
beside it for the older tables that quoted it.
usage: /usr/bin/python3 paired.py [FOLDER ...] [--defaults STEM]
  the table of "The other collapse parameters":   paired.py
  the sleep_speed / lift_speed table above it:     paired.py edmd-r0 edmd-seed1 --defaults ''"""
import argparse
import csv
import os
import statistics as st

from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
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
    ("sleep1e-2", "`sleep_speed` = 1e-2 (x 10)"),
    ("sleep3e-3", "`sleep_speed` = 3e-3 (x 3)"),
    ("sleep3e-4", "`sleep_speed` = 3e-4 (/ 3.3)"),
    ("lift3e-4", "`lift_speed` = 3e-4 (/ 3.3)"),
    ("lift1e-4", "`lift_speed` = 1e-4 (/ 10)"),
]


def file_name(stem):
    return f"on-edmd-{stem}.csv" if stem else "on-edmd.csv"


def load(folders, stem):
    """The rows of every folder's file (those that have it), each tagged with its folder."""
    rows = []
    for d in folders:
        path = os.path.join(d, file_name(stem))
        if os.path.exists(path):
            rows += [dict(r, folder=d) for r in csv.DictReader(open(path))]
    return rows


def key(row):
    return (row["folder"], row["arch"], row["trial"])


def broke(rows):
    return sum(r["outcome"] == "broke" for r in rows)


def state_name(row, several):
    folder = os.path.basename(row["folder"].rstrip("/"))
    return f"{folder}:{row['arch']}" if several else str(row["arch"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folders", nargs="*", default=[os.path.join(HERE, "edmd-pure-r1")])
    ap.add_argument("--defaults", default="default",
                    help="the defaults' file is on-edmd-STEM.csv (on-edmd.csv if STEM is empty)")
    args = ap.parse_args()
    several = len(args.folders) > 1
    defaults = {key(r): r for r in load(args.folders, args.defaults)}
    if not defaults:
        raise SystemExit(f"paired.py: no {file_name(args.defaults)} in {', '.join(args.folders)}")
    print("| EDMD setting | trials (states x kick sequences) | broke | states that broke | "
          "the same trials at the defaults: broke | McNemar p | Fisher p | mean wall s per "
          "trial (defaults, same trials) | median drift of held arches [mm] |")
    print("|---|---|---|---|---|---|---|---|---|")
    rows_of = [(args.defaults, "defaults")] + [(n, l) for n, l in LABELS[1:] if n != args.defaults]
    for name, label in rows_of:
        rows = load(args.folders, name) if name != args.defaults else list(defaults.values())
        if not rows:
            continue
        missing = [key(r) for r in rows if key(r) not in defaults]
        if missing:
            raise SystemExit(f"paired.py: {name}: no default trial for {missing[:3]}")
        ref = [defaults[key(r)] for r in rows]
        if any(r["kick_seed"] != q["kick_seed"] for r, q in zip(rows, ref)):
            raise SystemExit(f"paired.py: {name}: a trial has other kicks than its default")
        b, rb = broke(rows), broke(ref)
        states = sorted({(r["folder"], int(r["arch"])) for r in rows if r["outcome"] == "broke"})
        states = [state_name({"folder": f, "arch": a}, several) for f, a in states]
        only_here = sum(r["outcome"] == "broke" and q["outcome"] != "broke"
                        for r, q in zip(rows, ref))
        only_default = sum(q["outcome"] == "broke" and r["outcome"] != "broke"
                           for r, q in zip(rows, ref))
        discordant = only_here + only_default
        p = (stats.binomtest(min(only_here, only_default), discordant, 0.5).pvalue
             if discordant else 1.0)
        fisher = stats.fisher_exact([[b, len(rows) - b], [rb, len(ref) - rb]]).pvalue
        n_trials = len({r["trial"] for r in rows})
        n_states = len({(r["folder"], r["arch"]) for r in rows})
        wall = st.mean(float(r["wall_seconds"]) for r in rows)
        wall_ref = st.mean(float(r["wall_seconds"]) for r in ref)
        held = [float(r["drift"]) for r in rows if r["outcome"] == "held" and r.get("drift")]
        drift = f"{1e3 * st.median(held):.3g}" if held else "-"
        is_default = name == args.defaults
        print(f"| {label} | {len(rows)} ({n_states} x {n_trials}) | {b} | "
              f"{', '.join(states) or '-'} | {rb} | "
              f"{'-' if is_default else f'{p:.2g}'} | {'-' if is_default else f'{fisher:.2g}'} | "
              f"{wall:.1f} ({wall_ref:.1f}) | {drift} |")


if __name__ == "__main__":
    main()
