#!/usr/bin/env python3
"""Where the originals' flow of a sweep comes from, removal by removal: for each (engine, r, chi)
of the sweep folders given, the medians over realizations of Q_tilde, of the arch removals
that let original disks out before the next removal, of those that failed to (the next removal
came first), and of the original exits per removal that let them out, until the next removal
(tools/py/clogsim_data.py, removal_outcomes). When the kicks break no clog (Box2D), the
originals per release are the avalanche after a removal. Every exit after the first removal lies
between two removals, so the product of the released removals and the originals per release,
over the duration, is nearly Q_tilde on any engine: it is printed as a check of the bookkeeping.
usage: /usr/bin/python3 avalanches.py DIR [DIR ...]"""
import math
import os
import statistics as st
import sys

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "py"))
import clogsim_data as cd  # noqa: E402


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    print("| sweep | engine | r | chi | runs | median Q_tilde [1/s] | removals letting originals "
          "out | failing to | originals per release | product / duration [1/s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for folder in argv:
        try:
            runs = [x for x in cd.load_sweep(folder) if x.has_exits()]
            cells = sorted({(x.engine, x.r if x.chi > 0 else 0.0, x.chi) for x in runs})
            for engine, r, chi in cells:
                cell = [x for x in runs if x.engine == engine and x.chi == chi
                        and (chi == 0 or x.r == r)]
                outcomes = [cd.removal_outcomes(x.folder, "original") for x in cell]
                duration = st.median(float(cd.read_summary(x.folder).get("duration", 150.0))
                                     for x in cell)
                released = st.median(o[0] for o in outcomes)
                releases = [o[2] for o in outcomes if not math.isnan(o[2])]  # nan: none released
                per = st.median(releases) if releases else float("nan")
                print(f"| {os.path.basename(os.path.normpath(folder))} | {engine} | "
                      f"{'-' if chi == 0 else f'{r:g}'} | {chi:g} | {len(cell)} | "
                      f"{st.median(x.Q_tilde for x in cell):.3f} | {released:g} | "
                      f"{st.median(o[1] for o in outcomes):g} | {per:.2f} | "
                      f"{released * per / duration:.3f} |")
        except cd.DataError as e:
            sys.stderr.write(f"avalanches.py: {e}\n")
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
