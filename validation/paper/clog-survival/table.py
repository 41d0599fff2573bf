#!/usr/bin/env python3
"""Summarise `clogsim clog-survival` CSV files, one line per file (Markdown table).

usage: table.py [--by-added] FILE.csv ...

For each file: clogged states, trials, trials in which the clog broke (the first disk left
through the aperture), states that broke in every one of their trials, the median time to the
break, and (files with the column) the median drift of the arch disks in the trials that held.
Files without an `outcome` column (the arch-angle tables beside them) are left out, with a line on
standard error.
With --by-added: all files pooled, one line for the arches with added disks and one for those
without (files with the n_added column).
"""
import csv
import statistics
import sys


def summarise(path, rows=None):
    rows = list(csv.DictReader(open(path))) if rows is None else rows
    if not rows:
        return None
    by_state = {}
    for r in rows:
        by_state.setdefault((r.get("source", ""), r["arch"]), []).append(r["outcome"] == "broke")
    broke = [r for r in rows if r["outcome"] == "broke"]
    held_drift = [float(r["drift"]) for r in rows if r["outcome"] == "held" and "drift" in r]
    return {
        "states": len(by_state),
        "trials": len(rows),
        "broke": len(broke),
        "states_any": sum(any(v) for v in by_state.values()),
        "states_all": sum(all(v) for v in by_state.values()),
        "median_break": statistics.median(float(r["time"]) for r in broke) if broke else None,
        "held_drift": statistics.median(held_drift) if held_drift else None,
    }


def main(args):
    by_added = "--by-added" in args
    paths = [a for a in args if a != "--by-added"]
    if not paths or any(p.startswith("-") for p in paths):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    trial_files = [p for p in paths if "outcome" in (csv.DictReader(open(p)).fieldnames or [])]
    for p in paths:
        if p not in trial_files:
            print(f"table.py: {p}: no 'outcome' column, not a trial file; left out", file=sys.stderr)
    paths = trial_files
    groups = [(p, None) for p in paths]
    if by_added:
        rows = []
        for p in paths:
            for r in csv.DictReader(open(p)):
                r["source"] = p
                rows.append(r)
        groups = [("arches with added disks", [r for r in rows if int(r["n_added"]) > 0]),
                  ("arches without", [r for r in rows if int(r["n_added"]) == 0])]
    print("| file | states | trials | trials broke | states broke in any / every trial "
          "| median time to break [s] | median drift when held [mm] |")
    print("|---|---|---|---|---|---|---|")
    for p, rows in groups:
        s = summarise(p, rows)
        if s is None:
            print(f"| {p} | 0 | 0 | | | | |")
            continue
        mb = f"{s['median_break']:.2f}" if s["median_break"] is not None else "-"
        hd = f"{1e3 * s['held_drift']:.3g}" if s["held_drift"] is not None else "-"
        print(f"| {p} | {s['states']} | {s['trials']} | {s['broke']} | "
              f"{s['states_any']} / {s['states_all']} | {mb} | {hd} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
