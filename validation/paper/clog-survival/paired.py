#!/usr/bin/env python3
"""The paired sensitivity tables of validation/README.md ("Sensitivity"): each
on-edmd-SETTING.csv of the FOLDERs (default: edmd-pure-r1 beside this script) against the same
(folder, arch, trial) rows of FOLDER/on-edmd-DEFAULTS.csv (checked: the same kick_seed, so a trial
and its default share the clogged state and the kicks), with an exact sign test over the clogged
states.

The unit of the test is the clogged state (folder, arch), not the trial. The kick sequences of one
state share that state, and they break or hold together (in `lift_speed` x 10, 9 of the 10
trials that broke only there come from states 2, 4 and 6, which broke in all three sequences
there and in none at the defaults), so its trials are not independent, and a test that counts
them as independent (McNemar's exact test over trials, or Fisher's test, as this script did
before) gives p values that are too small. The rule:

* a state's outcome under a setting is the fraction of its trials that broke, over the trials
  that the setting's file has (trial k of the state at the setting against trial k at the
  defaults: the same trials, so both fractions have the same denominator);
* a state counts as "more" if its fraction is larger at the setting than at the defaults,
  "fewer" if smaller, and a tie (the same number of broken trials) is dropped;
* p is the exact two-sided sign test on the states that are not tied: binomial, p = 1/2, the
  smaller of the two counts against their sum.

Why this test: under the null (the setting changes nothing, so a state's outcomes at the setting
and at the defaults have one joint law that swapping the two labels leaves unchanged) each untied
state is "more" or "fewer" with probability 1/2, whatever the correlation of its trials and however
fragile the state; the states, distinct clogs with kick streams of their own, are taken as
independent. It needs no model of that correlation (a per-trial test does, and assumed none).
With a single trial per state the fraction is 0 or 1, the untied states are the discordant
trials, and the test is exactly McNemar's exact test, so the single-trial rows keep their
earlier p values. Coarser per-state rules lose information: "broke if any trial broke" calls
3 of 3 against 2 of 3 a tie (state 8 under `lift_speed` x 10). A sign-flip permutation test on the
per-state differences of the fractions would weigh a 3-of-3 change above a 1-of-3 one; it is
exact under the same null too, and on every row that the commands below and in
clog-survival/README.md print it gives the same p as the sign test (checked: where the untied
states differ in both directions, they differ by the same amount), so the sign test, the
simpler one to state and to check by hand, is the one printed.

The per-trial counts are printed as description (the trials that broke only at the setting /
only at the defaults), labelled as not independent; --per-trial adds the earlier per-trial
McNemar and Fisher p values, for comparison with tables that quoted them (not for inference).

A STEM ending in .csv is taken as the file name itself, so any two clog-survival CSVs of the
same states and kick seeds can be compared, e.g. the separated Box2D states on both engines:
  paired.py box2d-edge0-r0 --defaults on-box2d-sep.csv --settings on-edmd-sep.csv
usage: /usr/bin/python3 paired.py [FOLDER ...] [--defaults STEM] [--settings STEM ...] [--per-trial]
  the table of "The other collapse parameters":   paired.py
  the sleep_speed / lift_speed table above it:     paired.py edmd-r0 edmd-seed1 --defaults ''"""
import argparse
import csv
import os
import statistics as st
from collections import defaultdict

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
    ("tc1e-6", "`tc` = 1e-6 (x 10)"),
    ("tc1e-8", "`tc` = 1e-8 (/ 10)"),
]
# the rows printed when --settings is not given (the tc rows only on request: the tables quoted
# in validation/README.md have none)
DEFAULT_ROWS = [n for n, _ in LABELS if not n.startswith("tc")]


def file_name(stem):
    if stem.endswith(".csv"):
        return stem
    return f"on-edmd-{stem}.csv" if stem else "on-edmd.csv"


def load(folders, stem):
    """The rows of every folder's file (those that have it), each tagged with its folder."""
    rows = []
    for d in folders:
        path = os.path.join(d, file_name(stem))
        if os.path.exists(path):
            with open(path) as f:
                rows += [dict(r, folder=d) for r in csv.DictReader(f)]
    return rows


def key(row):
    return (row["folder"], row["arch"], row["trial"])


def is_broke(row):
    return row["outcome"] == "broke"


def broke(rows):
    return sum(is_broke(r) for r in rows)


def state_name(row, several):
    folder = os.path.basename(row["folder"].rstrip("/"))
    return f"{folder}:{row['arch']}" if several else str(row["arch"])


def sign_test(more, fewer):
    """Exact two-sided sign test (binomial, p = 1/2) of more against fewer; 1 if both are 0."""
    n = more + fewer
    return stats.binomtest(min(more, fewer), n, 0.5).pvalue if n else 1.0


def per_state(rows, ref):
    """(more, fewer): the states whose fraction of broken trials is larger / smaller in rows
    than in ref, the paired default trials (ref[i] is the default of rows[i]). The fractions of a
    state have the same denominator, so comparing the broken counts compares the fractions."""
    count = defaultdict(lambda: [0, 0])
    for r, q in zip(rows, ref):
        c = count[(r["folder"], r["arch"])]
        c[0] += is_broke(r)
        c[1] += is_broke(q)
    more = sum(a > b for a, b in count.values())
    fewer = sum(a < b for a, b in count.values())
    return more, fewer


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folders", nargs="*", default=[os.path.join(HERE, "edmd-pure-r1")])
    ap.add_argument("--defaults", default="default",
                    help="the defaults' file is on-edmd-STEM.csv (on-edmd.csv if STEM is empty; "
                    "STEM itself if it ends with .csv)")
    ap.add_argument("--settings", nargs="+", metavar="STEM",
                    help="the settings to compare, in this order (default: the rows of the tables "
                    "in validation/README.md; the tc rows, tc1e-6 and tc1e-8, only when named)")
    ap.add_argument("--per-trial", action="store_true",
                    help="add the per-trial McNemar and Fisher p values of the earlier tables "
                    "(they treat the trials of one state as independent: not valid as tests)")
    args = ap.parse_args()
    several = len(args.folders) > 1
    defaults = {key(r): r for r in load(args.folders, args.defaults)}
    if not defaults:
        raise SystemExit(f"paired.py: no {file_name(args.defaults)} in {', '.join(args.folders)}")
    label_of = dict(LABELS)
    label_of[args.defaults] = args.defaults if args.defaults.endswith(".csv") else "defaults"
    names = args.settings if args.settings is not None else DEFAULT_ROWS[1:]
    rows_of = [args.defaults] + [n for n in names if n != args.defaults]
    for name in args.settings or []:
        if not load(args.folders, name):
            raise SystemExit(f"paired.py: no {file_name(name)} in {', '.join(args.folders)}")
    extra = " per-trial McNemar p (not valid) | per-trial Fisher p (not valid) |" \
        if args.per_trial else ""
    print("| EDMD setting | trials (states x kick sequences) | broke | states that broke | "
          "the same trials at the defaults: broke | trials broke only here / only at the "
          "defaults (not independent) | states with more / fewer broken trials than at the "
          "defaults | sign test p, per state |" + extra + " mean wall s per "
          "trial (defaults, same trials) | median drift of held arches [mm] |")
    print("|---" * (10 + 2 * args.per_trial) + "|")
    for name in rows_of:
        label = label_of.get(name, name)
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
        states = sorted({(r["folder"], int(r["arch"])) for r in rows if is_broke(r)})
        states = [state_name({"folder": f, "arch": a}, several) for f, a in states]
        only_here = sum(is_broke(r) and not is_broke(q) for r, q in zip(rows, ref))
        only_default = sum(is_broke(q) and not is_broke(r) for r, q in zip(rows, ref))
        more, fewer = per_state(rows, ref)
        p = sign_test(more, fewer)
        n_trials = len({r["trial"] for r in rows})
        n_states = len({(r["folder"], r["arch"]) for r in rows})
        wall = st.mean(float(r["wall_seconds"]) for r in rows)
        wall_ref = st.mean(float(r["wall_seconds"]) for r in ref)
        held = [float(r["drift"]) for r in rows if r["outcome"] == "held" and r.get("drift")]
        drift = f"{1e3 * st.median(held):.3g}" if held else "-"
        is_default = name == args.defaults
        cells = ["-"] * 3 if is_default else [f"{only_here} / {only_default}",
                                              f"{more} / {fewer}", f"{p:.3g}"]
        if args.per_trial:
            mcnemar = sign_test(only_here, only_default)
            fisher = stats.fisher_exact([[b, len(rows) - b], [rb, len(ref) - rb]]).pvalue
            cells += ["-"] * 2 if is_default else [f"{mcnemar:.2g}", f"{fisher:.2g}"]
        print(f"| {label} | {len(rows)} ({n_states} x {n_trials}) | {b} | "
              f"{', '.join(states) or '-'} | {rb} | {' | '.join(cells)} | "
              f"{wall:.1f} ({wall_ref:.1f}) | {drift} |")


if __name__ == "__main__":
    main()
