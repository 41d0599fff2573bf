#!/usr/bin/env python3
"""The collapse-parameter test of issue 3 on full realizations: each sweep folder given (default:
pure-tc1e-6 and pure-tc1e-8 beside this script) against the same realizations (same seeds,
deposits and kicks) of the reference sweep (default: pure). Prints two Markdown tables, one row
per sweep, on the realizations finished in both (rows of results.csv, which `clogsim sweep`
rewrites as each finishes):
1. Q_tilde: the medians on the pairs, the median of the paired differences, Wilcoxon's
   signed-rank test on them and Mann-Whitney's U test on the two sets, ignoring the pairing
   (tools/py/crosscheck.py's signed_rank and mann_whitney, exact with ties), and the pairs;
2. the rest: arches removed per run (mean and standard deviation, signed-rank p), the gaps
   between consecutive exits of original disks pooled over the pairs (how many, P(gap >= 1 s),
   two-sample Kolmogorov-Smirnov p, scipy.stats.ks_2samp), and the events of the sweep over the
   reference's, pair by pair (median and range): what the setting costs;
3. where a difference in Q_tilde comes from: the flow rate while grains flow (exits of original
   disks per second over exit-to-exit intervals below 1 s, clogsim_data.flowing_rate; median
   and signed-rank p on the pairs) and the clogs of at least 1 s that broke under the kicks (an
   exit ended them) rather than lasting until the 5 s rule removed their arch
   (clogsim_data.long_clogs): counted over the pairs, and tested by the signed-rank test on the
   share per run, pair by pair (the pairs with such clogs on both sides). (Fisher's exact test on
   the pooled counts, used here until 2026-12-25, took the clogs of one run as independent.)
usage: /usr/bin/python3 paired.py [--reference DIR] [DIR ...]"""
import argparse
import math
import os
import statistics as st
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "tools", "py"))
import clogsim_data as cd  # noqa: E402
import crosscheck  # noqa: E402


def finished(folder):
    """{realization: Run} of the finished realizations of a sweep folder of one cell (engine, r,
    chi) ({} if none yet); a folder of several cells is refused (their realizations share
    indices)."""
    try:
        runs = cd.load_sweep(folder)
    except cd.NoFinishedRuns:
        return {}
    except cd.DataError as e:
        sys.exit(f"paired.py: {e}")
    cells = sorted({(run.engine, run.r, run.chi) for run in runs})
    if len(cells) > 1:
        listed = ", ".join(f"{e} r = {r:g} chi = {c:g}" for e, r, c in cells)
        sys.exit(f"paired.py: {folder} holds {len(cells)} cells ({listed}): give sweep folders "
                 "of one engine, r and chi")
    return {run.realization: run for run in runs}


def pairs(ref, other):
    """The realizations finished in both, checked to be the same realizations: the same r, chi
    and seed (so the same deposit and kicks)."""
    common = sorted(set(ref) & set(other))
    for i in common:
        x, y = ref[i], other[i]
        if (x.r, x.chi) != (y.r, y.chi) or (x.seed is not None and y.seed is not None
                                            and x.seed != y.seed):
            sys.exit(f"paired.py: realization {i} is r = {x.r:g}, chi = {x.chi:g}, seed {x.seed} "
                     f"in the reference and r = {y.r:g}, chi = {y.chi:g}, seed {y.seed} in the "
                     "other sweep: not the same realizations")
    return common, [ref[i] for i in common], [other[i] for i in common]


def q_row(name, ref, other):
    common, a, b = pairs(ref, other)
    if not common:
        return f"| {name} | 0 | - | - | - | - | - | - |"
    qa, qb = [r.Q_tilde for r in a], [r.Q_tilde for r in b]
    diff = [y - x for x, y in zip(qa, qb)]
    wil = crosscheck.signed_rank(qa, qb).pvalue
    mw = crosscheck.mann_whitney(qb, qa).pvalue
    listed = ", ".join(f"{x:.2f}/{y:.2f}" for x, y in zip(qa, qb))
    return (f"| {name} | {len(common)} ({', '.join(map(str, common))}) | {st.median(qa):.3f} | "
            f"{st.median(qb):.3f} | {st.median(diff):+.3f} | {wil:.3g} | {mw:.3g} | {listed} |")


def mean_sd(values):
    return f"{st.mean(values):.2f} ± {st.stdev(values):.2f}" if len(values) > 1 else "-"


def rest_row(name, ref, other):
    import numpy as np
    from scipy import stats
    common, a, b = pairs(ref, other)
    if not common:
        return f"| {name} | 0 | - | - | - | - | - | - |"
    na, nb = [r.arches_removed for r in a], [r.arches_removed for r in b]
    # the gaps of the pairs in which both runs have them (a run whose egress.csv stops short has
    # none, and its partner's are left out with it)
    both = [(x, y) for x, y in zip(a, b) if x.gaps().size and y.gaps().size]
    ga = np.concatenate([x.gaps() for x, _ in both]) if both else np.zeros(0)
    gb = np.concatenate([y.gaps() for _, y in both]) if both else np.zeros(0)
    ks = stats.ks_2samp(ga, gb).pvalue if ga.size and gb.size else float("nan")
    ratios = [y.events / x.events for x, y in zip(a, b) if x.events and y.events]
    cost = (f"{st.median(ratios):.2f} ({min(ratios):.2f}-{max(ratios):.2f})" if ratios else "-")
    return (f"| {name} | {len(common)} | {mean_sd(na)} / {mean_sd(nb)} | "
            f"{crosscheck.signed_rank(na, nb).pvalue:.3g} | {ga.size} / {gb.size} | "
            f"{np.mean(ga >= 1.0):.4f} / {np.mean(gb >= 1.0):.4f} | {ks:.3g} | {cost} |")


def how_row(name, ref, other):
    from scipy import stats
    common, a, b = pairs(ref, other)
    # the pairs in which both runs hold all their exits (as for the gaps of rest_row); a pair
    # without a flowing interval on either side is left out of the flow rates
    both = [(x, y) for x, y in zip(a, b) if x.has_exits() and y.has_exits()]
    if not both:
        return f"| {name} | 0 of {len(common)} | - | - | - | - |"
    rates = [(cd.flowing_rate(x.folder), cd.flowing_rate(y.folder)) for x, y in both]
    rates = [(u, v) for u, v in rates if not (math.isnan(u) or math.isnan(v))]
    fa, fb = [u for u, _ in rates], [v for _, v in rates]
    ca = [cd.long_clogs(x.folder) for x, _ in both]
    cb = [cd.long_clogs(y.folder) for _, y in both]
    la, ba = sum(n for n, _ in ca), sum(k for _, k in ca)
    lb, bb = sum(n for n, _ in cb), sum(k for _, k in cb)

    def share(broke, long):
        return f"{broke} of {long} ({100 * broke / long:.0f} %)" if long else "0 of 0"
    shares = [(k / n, m / l) for (n, k), (l, m) in zip(ca, cb) if n and l]
    test = (f"{crosscheck.signed_rank([u for u, _ in shares], [v for _, v in shares]).pvalue:.3g}"
            f" ({len(shares)})" if shares else "-")
    flow = (f"{st.median(fa):.2f} / {st.median(fb):.2f} | "
            f"{crosscheck.signed_rank(fa, fb).pvalue:.3g}" if rates else "- | -")
    return (f"| {name} | {len(both)} of {len(common)} | {flow} | {share(ba, la)} / "
            f"{share(bb, lb)} | {test} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reference", default=os.path.join(HERE, "pure"))
    ap.add_argument("sweeps", nargs="*",
                    default=[os.path.join(HERE, d) for d in ("pure-tc1e-6", "pure-tc1e-8")])
    args = ap.parse_args()
    ref = finished(args.reference)
    ref_name = os.path.basename(os.path.normpath(args.reference))
    sweeps = [(os.path.basename(os.path.normpath(f)), finished(f)) for f in args.sweeps]
    q_header = (f"sweep | realizations paired | median Q_tilde {ref_name} [1/s] | median "
                f"Q_tilde sweep [1/s] | median difference | signed-rank p | Mann-Whitney p | "
                f"pairs {ref_name}/sweep")
    rest_header = (f"sweep | pairs | arches removed {ref_name} / sweep | signed-rank p | gaps "
                   f"{ref_name} / sweep | P(gap >= 1 s) {ref_name} / sweep | KS p (gaps) | "
                   f"events sweep / {ref_name}")
    how_header = (f"sweep | pairs | flowing rate {ref_name} / sweep [1/s] | signed-rank p | "
                  f"clogs >= 1 s broken by the kicks {ref_name} / sweep | signed-rank p on "
                  f"the shares (pairs)")
    for k, (header, row) in enumerate(((q_header, q_row), (rest_header, rest_row),
                                       (how_header, how_row))):
        if k:
            print()
        print(f"| {header} |")
        print("|" + "---|" * (header.count("|") + 1))
        for name, runs in sweeps:
            print(row(name, ref, runs))

if __name__ == "__main__":
    main()
