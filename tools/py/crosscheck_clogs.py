"""What ends the clogs, for `clogsim crosscheck` (crosscheck.py): per configuration (r, chi) and
engine, from the egress.csv (and arches.jsonl) of every run that holds all its exits:

* the clogs of at least 1 s that ended (clogsim_data.long_clogs), and how many of them an exit
  ended, under the kicks, before the clog rule removed their arch: pooled counts, and the median
  over runs of each run's share;
* the arch removals that let original disks out before the next removal, those that failed to,
  and the original exits per removal that let them out, until the next one (medians over runs;
  clogsim_data.removal_outcomes). Where the kicks break no clog, the last is the avalanche after
  a removal.

Mann-Whitney's U test (crosscheck.mann_whitney: exact, ties included) between the engines on the
per-run values. Descriptive: not part of the verdict, which is about the flow."""

from __future__ import annotations

import math
import statistics as st

import clogsim_data as cd

# (label, per-run function of a run folder)
FIGURES = [
    ("share of the clogs >= 1 s broken by the kicks", cd.broken_share),
    ("removals letting originals out, per run", lambda f: cd.removal_outcomes(f, "original")[0]),
    ("removals failing to (the next came first), per run",
     lambda f: cd.removal_outcomes(f, "original")[1]),
    ("originals out per removal that let them out", lambda f: cd.removal_outcomes(f, "original")[2]),
]


def _values(runs, f):
    out = [float(f(x.folder)) for x in runs]
    return [v for v in out if not math.isnan(v)]


def _median(v):
    return cd.fmt(st.median(v), 3) if v else "-"


def section(runs, engines, configs, mann_whitney):
    """Markdown lines for the configurations where both engines have runs with all their exits."""
    ea, eb = engines
    lines = ["## What ends the clogs", "",
             "Per run, from egress.csv: the clogs of at least 1 s that ended, and the share an "
             "exit ended (under the kicks) before the 5 s rule removed their arch; the arch "
             "removals that let original disks out before the next removal, those that failed "
             "to, and the originals out per removal that let them out (where the kicks break no "
             "clog: the avalanche after a removal). Medians over runs, Mann-Whitney p between the "
             "engines on the per-run values (clogsim_data.long_clogs, removal_outcomes). "
             "Descriptive: not part of the verdict.", ""]
    rows = []
    for r, chi in configs:
        sel = [[x for x in runs if x.engine == e and x.r == r and x.chi == chi and x.has_exits()]
               for e in engines]
        if not all(sel):
            continue
        pooled = [[cd.long_clogs(x.folder) for x in side] for side in sel]
        counts = [f"{sum(k for _, k in p)} of {sum(n for n, _ in p)}" for p in pooled]
        rows.append(f"| {r:g} | {chi:g} | clogs >= 1 s broken by the kicks (pooled) | "
                    f"{counts[0]} | {counts[1]} | |")
        for label, f in FIGURES:
            a, b = _values(sel[0], f), _values(sel[1], f)
            p = f"{mann_whitney(a, b).pvalue:.2g}" if a and b else "-"
            rows.append(f"| {r:g} | {chi:g} | {label} | {_median(a)} | {_median(b)} | {p} |")
    if not rows:
        return lines + ["(No configuration with runs of both engines that hold their exits.)",
                        ""]
    return lines + [f"| r | chi | median per run | {ea} | {eb} | MW p |",
                    "|---|---|---|---|---|---|"] + rows + [""]
