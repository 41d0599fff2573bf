#!/usr/bin/env python3
"""Which clogged states held, by the shape of their arch: the largest branch-vector angle
theta_max of the arch (arches.jsonl, core/arch_angles.hpp) beside the outcome of every
`clogsim clog-survival` trial of that state.

usage: angles.py extract RUN/arches.jsonl > FOLDER/arch-angles.csv
       angles.py table [--bins 135,180] FOLDER/arch-angles.csv FOLDER/on-X.csv [...] ...

extract: one row per arch of a run (the arch index of clog-survival's CSVs is the line of
  arches.jsonl): arch, disks, n_added, max_angle_deg (empty for an arch without inner disks),
  weak.
table: every arch-angles.csv is followed by the clog-survival CSVs of its states; the rows are
  joined by arch index (the arch's disk count is checked against the CSV's arch_disks), and for
  each CSV file name (pooled over folders) the states are counted by theta_max in the bins
  [0, b1), [b1, b2), ..., [bn, 360): states that broke in any trial / states. Then the states
  one by one, sorted by theta_max.
"""
import csv
import json
import os
import sys


def extract(path):
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow(["arch", "disks", "n_added", "max_angle_deg", "weak"])
    with open(path) as f:
        for k, line in enumerate(f):
            a = json.loads(line)
            angle = a.get("max_angle_deg")
            w.writerow([k, len(a.get("disks", [])), a.get("n_added", 0),
                        "" if angle is None else repr(float(angle)), int(bool(a.get("weak")))])
    return 0


def read_angles(path):
    return {int(r["arch"]): r for r in csv.DictReader(open(path))}


def table(args):
    bins = [135.0, 180.0]
    if args[:1] == ["--bins"]:
        bins = [float(x) for x in args[1].split(",")]
        args = args[2:]
    edges = [0.0] + bins + [360.0]
    labels = [f"[{lo:g}, {hi:g})" for lo, hi in zip(edges, edges[1:])]
    states = {}  # csv file name -> [(theta, broke, where)]
    angles = None
    for path in args:
        if os.path.basename(path) == "arch-angles.csv":
            angles = read_angles(path)
            continue
        if angles is None:
            raise SystemExit(f"angles.py: {path} comes before any arch-angles.csv")
        by_arch = {}
        for r in csv.DictReader(open(path)):
            a = angles[int(r["arch"])]
            if r.get("arch_disks") and int(r["arch_disks"]) != int(a["disks"]):
                raise SystemExit(f"angles.py: {path}, arch {r['arch']}: {r['arch_disks']} disks "
                                 f"there, {a['disks']} in arch-angles.csv: not the same run")
            by_arch.setdefault(int(r["arch"]), []).append(r["outcome"] == "broke")
        for k, outcomes in by_arch.items():
            theta = angles[k]["max_angle_deg"]
            if theta == "":
                continue  # no inner disk: no angle
            states.setdefault(os.path.basename(path), []).append(
                (float(theta), any(outcomes), f"{os.path.dirname(path)} #{k}"))
    print("| trials | " + " | ".join(f"theta_max in {b}: broke / states" for b in labels)
          + " |")
    print("|---|" + "---|" * len(labels))
    for name, rows in sorted(states.items()):
        cells = []
        for lo, hi in zip(edges, edges[1:]):
            sel = [b for t, b, _ in rows if lo <= t < hi]
            cells.append(f"{sum(sel)} / {len(sel)}")
        print(f"| {name} | " + " | ".join(cells) + " |")
    for name, rows in sorted(states.items()):
        print(f"\n{name}, by theta_max [deg] (b: broke, h: held):")
        print(" ".join(f"{t:.0f}{'b' if b else 'h'}" for t, b, _ in sorted(rows)))
    return 0


def main(args):
    if len(args) == 2 and args[0] == "extract":
        return extract(args[1])
    if len(args) >= 3 and args[0] == "table":
        return table(args[1:])
    print(__doc__.strip(), file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
