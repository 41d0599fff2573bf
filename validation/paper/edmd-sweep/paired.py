#!/usr/bin/env python3
"""The collapse-parameter test of issue 3 on full realizations: each sweep folder given (default:
pure-tc1e-6 and pure-tc1e-8 beside this script) against the same realizations (same seeds,
deposits and kicks) of the reference sweep (default: pure), from their results.csv. Prints one
Markdown row per sweep: realizations paired, the medians of Q_tilde on those pairs, the median of
the paired differences, and two tests on them, both exact (tools/py/crosscheck.py, with ties):
Wilcoxon's signed-rank test on the paired differences (signed_rank) and Mann-Whitney's U test on
the two sets, ignoring the pairing (mann_whitney). Only finished realizations (rows of
results.csv, which `clogsim sweep` rewrites as each finishes) count.
usage: /usr/bin/python3 paired.py [--reference DIR] [DIR ...]"""
import argparse
import csv
import os
import statistics as st
import sys


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "tools", "py"))
import crosscheck  # noqa: E402


def q_tilde(folder):
    """{realization: Q_tilde} of the finished realizations of a sweep folder."""
    path = os.path.join(folder, "results.csv")
    if not os.path.isfile(path):
        sys.exit(f"paired.py: {path}: no such file (not a sweep folder, or nothing finished)")
    with open(path) as f:
        return {int(row["realization"]): float(row["Q_tilde"]) for row in csv.DictReader(f)}


def row(name, ref, other):
    common = sorted(set(ref) & set(other))
    if not common:
        return f"| {name} | 0 | - | - | - | - | - |"
    a = [ref[i] for i in common]
    b = [other[i] for i in common]
    diff = [y - x for x, y in zip(a, b)]
    wil = crosscheck.signed_rank(a, b).pvalue
    mw = crosscheck.mann_whitney(b, a).pvalue
    pairs = ", ".join(f"{x:.2f}/{y:.2f}" for x, y in zip(a, b))
    return (f"| {name} | {len(common)} ({', '.join(map(str, common))}) | {st.median(a):.3f} | "
            f"{st.median(b):.3f} | {st.median(diff):+.3f} | {wil:.3g} | {mw:.3g} | {pairs} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reference", default=os.path.join(HERE, "pure"))
    ap.add_argument("sweeps", nargs="*",
                    default=[os.path.join(HERE, d) for d in ("pure-tc1e-6", "pure-tc1e-8")])
    args = ap.parse_args()
    ref = q_tilde(args.reference)
    ref_name = os.path.basename(os.path.normpath(args.reference))
    print(f"| sweep | realizations paired | median Q_tilde {ref_name} [1/s] | median Q_tilde "
          f"sweep [1/s] | median difference | Wilcoxon p | Mann-Whitney p | "
          f"pairs {ref_name}/sweep |")
    print("|---|---|---|---|---|---|---|---|")
    for folder in args.sweeps:
        print(row(os.path.basename(os.path.normpath(folder)), ref, q_tilde(folder)))


if __name__ == "__main__":
    main()
