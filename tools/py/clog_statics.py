"""Does a clog stand by statics? The least residual forces of each clogged state of a run.

For every record of RUN/arches.jsonl (every disk when the clog rule ended the clog, 5 s after the
last exit) the disks at rest are kept and the moving ones left out, with the support they give.
Then the least total residual force is found that, added to contact forces inside the Coulomb
cones, holds every disk at rest. Per disk the residual is a force (x, y) and a torque excess
beyond a rolling resistance rho, and their L1 total is made as small as possible. This is a
linear problem for scipy's HiGHS, the rows of the engine's pile_imbalance
(events/group_statics.cpp) written again (pile_statics.balance_rows, shared with pile_statics). Contacts are the gaps below GAP times the smaller
radius (the engine's edmd.contact_gap by default), with the four silo walls; in a Box2D run the
walls carry Box2D's skin (box2d.edge_radius of its config.ini). Weights are proportional to the
disk's area.

At rest: by default, on the event-driven engine, velocity and spin exactly 0 (its sleepers). On
Box2D every disk counts: its kicks wake every body every 0.1 s, so none is ever exactly at rest.
Records written before the velocities were (clogsim before baa394b) take every disk at rest on
either engine. --rest-speed S sets the test: |v| <= S and |omega| r <= S.

A disk that needs a residual above 1e-5 of its weight cannot stand where it is. Disks at rest
without any contact are counted apart ("free": falling, re-injected, or rattling in a cage). They
need their whole weight and say nothing about the pile. Where the least total residual can sit
on several disks (the L1 optimum need not be unique), the ARCH's share is the least the arch can
carry among all force sets of that least total (a second linear problem, minimising the sum of
the arch disks' residuals, each over its own weight, the unit each is judged in).
"The arch stands" thus
means: whatever the pile cannot do, the arch's disks need no residual of their own. A third
problem leaves the other disks' residuals free: does the arch stand under SOME compressive load
from the disks touching it (the most lenient reading). The count of the pile's disks that need
a residual comes from whichever least-total optimum HiGHS returns (only "none" is unique).
Arches with a moving disk are counted
apart; a clog HiGHS finds no answer for is named and left out of the counts.

    clogsim clog-statics RUN [RUN ...] [--gap 1e-6] [--rho 1e-4] [--rest-speed S] [--csv OUT]
    (or python3 tools/py/clog_statics.py with the same arguments)

One line per clog: its time, the moving disks, the disks at rest with and without contacts, how
many need a residual (and the sum of all residuals in units of one large disk's weight), how
many of the arch's disks move and how many need a residual, and the largest residual of an arch
disk (over its weight) by the second and the third problem.

Exit status 2 for bad input: a --gap outside [0, 1], a --rho that is negative or not finite, a
--rest-speed that is negative or NaN, a --csv that cannot be written, a run file
that cannot be read (a config.ini line that is not name = value, a record of arches.jsonl
without its time or its disks).
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clogsim_data  # noqa: E402

if __name__ == "__main__":
    clogsim_data.ensure_scientific_python(__file__)
import numpy as np  # noqa: E402
from scipy.optimize import linprog  # noqa: E402
from scipy.sparse import lil_matrix, vstack  # noqa: E402

from pile_statics import balance_rows, contacts, run_setup  # noqa: E402
from trajectory import TrajectoryError  # noqa: E402  (a config.ini that cannot be read)

UNBALANCED = 1e-5  # residual / own weight above which a disk cannot stand
# HiGHS's feasibility tolerances (default 1e-7), in units of the largest weight: tight enough
# that a disk of 1/400 of that weight (r = 0.05) is judged at 1e-5 of its own (the tolerance is
# then 4e-7 of its weight). At 1e-10
# HiGHS failed on some clogged piles; a problem it fails at 1e-9 is solved again at its defaults,
# HiGHS's simplex and interior point are tried in turn, should one give no answer.
SOLVERS = (("highs", {"primal_feasibility_tolerance": 1e-9, "dual_feasibility_tolerance": 1e-9}),
           ("highs", {}), ("highs-ds", {}), ("highs-ipm", {}))


FALLBACKS = [0]  # problems that only a later entry of SOLVERS solved (reported by main)


class LpFailure(RuntimeError):
    """HiGHS found no answer to a residual problem (by any of SOLVERS)."""


def residuals(cs, weight, up, mu, rho, arch=None, alone=False):
    """Per disk, the least L1 residual (force x, y and torque excess) over its own weight. With
    `arch` (indices), the residuals of the optimum that charges those disks least among all
    optima of the least total; with `alone` too, the least those disks need whatever the other
    disks need (their residuals free: any compressive load the disks touching them could
    give)."""
    least, strict, lenient = arch_shares(cs, weight, up, mu, rho, arch or [])
    return least if not arch else lenient if alone else strict


def arch_shares(cs, weight, up, mu, rho, arch):
    """The three answers of residuals() at once, from one solution of the least total: (least,
    strict, lenient), each per disk over its own weight (strict and lenient are `least` when
    `arch` is empty)."""
    m, nc = len(weight), len(cs)
    A_eq, beq, A_ub, b_ub, bounds, w = balance_rows(cs, weight, up, mu, rho, slack=True)
    ncol = A_eq.shape[1]  # N_c, T_c per contact; sx+, sx-, sy+, sy-, u per disk
    total = np.concatenate([np.zeros(2 * nc), np.ones(5 * m)])

    def solve(cost, A, b):
        for k, (method, options) in enumerate(SOLVERS):
            r = linprog(cost, A_ub=A, b_ub=b, A_eq=A_eq, b_eq=beq, bounds=bounds,
                        method=method, options=options)
            if r.status == 0:
                FALLBACKS[0] += k > 0
                return r
        raise LpFailure(f"clog_statics: the residual problem failed: {r.message}")

    def per_disk(r):
        return r.x[2 * nc:].reshape(m, 5).sum(axis=1) / w  # over each disk's own weight

    first = solve(total, A_ub, b_ub)
    least = per_disk(first)
    if not len(arch):
        return least, least, least
    charged = np.zeros(ncol)
    for d in arch:
        charged[2 * nc + 5 * d:2 * nc + 5 * d + 5] = 1.0 / w[d]  # in its own weight
    # strict: keep the least total, up to a margin far below the arch disks' threshold
    margin = max(1e-7 * min(w[d] for d in arch), 1e-9)
    strict = per_disk(solve(charged, vstack([A_ub, lil_matrix(total)]).tocsr(),
                            np.append(b_ub, first.fun + margin)))
    # lenient: the other disks' residuals free, any load they could put on the arch
    lenient = per_disk(solve(charged, A_ub, b_ub))
    return least, strict, lenient


def at_rest_test(engine, rest_speed):
    """Whether a disk record is at rest (see the module's notes)."""
    if rest_speed is None:
        rest_speed = 0.0 if engine == "edmd" else math.inf
    if rest_speed == math.inf:
        return lambda d: True

    def test(d):
        v = math.hypot(d.get("vx", 0.0), d.get("vy", 0.0))
        return v <= rest_speed and abs(d.get("omega", 0.0)) * d["radius"] <= rest_speed
    return test


def clog_record_problem(rec):
    """What keeps an arches.jsonl record from being weighed, or None: besides what a drawing
    needs (the time, the arch's disks), every disk of the clogged state ("all")."""
    why = (clogsim_data.arch_record_problem(rec) or
           clogsim_data.disks_problem(rec, "all", required=True))
    if not why and not rec["all"]:
        why = 'the "all" list of the clogged state is empty'
    return why


def read_records(path):
    """The records of arches.jsonl (clogsim_data.read_jsonl): an unfinished last line is left out
    and said; any other line that is not JSON, or a record without what clog_record_problem
    asks for, raises DataError naming it."""
    records, cut_short = clogsim_data.read_jsonl(path, clog_record_problem)
    if cut_short:
        print(f"clog_statics: {path}: its last line is cut short: left out", file=sys.stderr)
    return records


def clog_rows(run, gap, rho, rest_speed=None):
    config, walls, mu = run_setup(run)
    up = np.array([0.0, 1.0])
    engine = config.get("run.engine", "edmd")
    skin = float(config.get("box2d.edge_radius", 0.01)) if engine == "box2d" else 0.0
    resting = at_rest_test(engine, rest_speed)
    rows = []
    for rec in read_records(os.path.join(run, "arches.jsonl")):
        every = sorted(rec["all"], key=lambda d: d["id"])
        rest = [d for d in every if resting(d)]
        index = {d["id"]: k for k, d in enumerate(rest)}
        pos = np.array([[d["x"], d["y"]] for d in rest]).reshape(-1, 2)
        rad = np.array([d["radius"] for d in rest])
        cs = contacts(pos, rad, walls, gap, skin) if len(rest) else []
        touched = np.zeros(len(rest), bool)
        for a, b, _ in cs:
            touched[a] = True
            if b >= 0:
                touched[b] = True
        arch_ids = [d["id"] for d in rec.get("disks", [])]
        arch = [index[i] for i in arch_ids if i in index]  # the arch's disks at rest
        failed = False
        try:
            if len(rest):
                res, arch_res, alone = arch_shares(cs, rad ** 2, up, mu, rho, arch)
            else:
                res = arch_res = alone = np.zeros(0)
        except LpFailure as e:
            print(f"{run}, clog {rec.get('index')}: {e}", file=sys.stderr)
            failed = True
            res = arch_res = alone = np.full(len(rest), math.nan)
        bad = touched & (res > UNBALANCED)
        big = max(d["radius"] for d in every)
        unknown = None if failed else 0  # the counts of a problem without an answer
        rows.append({
            "run": os.path.basename(os.path.normpath(run)),
            "engine": engine,
            "clog": rec.get("index"),
            "time": rec.get("time"),
            "found": bool(rec.get("found", bool(arch_ids))),
            "velocities": all("vx" in d for d in every),
            "disks": len(every),
            "moving": len(every) - len(rest),
            "in_contact": int(touched.sum()),
            "free": int((~touched).sum()),
            "contacts": len(cs),
            "unbalanced": unknown if failed else int(bad.sum()),
            "residual_weights": float((res * rad ** 2)[touched].sum() / big ** 2),
            "arch_disks": len(arch_ids),
            "arch_moving": len(arch_ids) - len(arch),
            "arch_unbalanced": unknown if failed else int(sum(arch_res[k] > UNBALANCED
                                                              for k in arch)),
            "arch_residual": float(max((arch_res[k] for k in arch), default=0.0)),
            "arch_unbalanced_alone": unknown if failed else int(sum(alone[k] > UNBALANCED
                                                                    for k in arch)),
            "arch_residual_alone": float(max((alone[k] for k in arch), default=0.0)),
            "failed": failed,
        })
    return rows


def option_problem(a):
    """Why --gap, --rho, --rest-speed or --csv cannot be used, or None: checked before any clog
    is weighed (a NaN or negative gap found no contact and every arch unbalanced; a NaN or
    negative rest speed took no disk at rest; a negative rho weighed a torque balance that no
    contact can give, a NaN or infinite one stopped in linprog with a traceback; a --csv into a
    missing folder failed after the table was printed)."""
    from draw import output_problem
    if not 0 <= a.gap <= 1:  # (NaN fails this too)
        return f"--gap {a.gap:g}: a fraction of the smaller radius, from 0 to 1"
    # rho is tan(edmd.support_angle), an angle the engine takes finite and >= 0 (0: the torques
    # balance exactly); a rest speed of 0 is the engine's sleepers, inf every disk (box2d's).
    if not 0 <= a.rho < math.inf:
        return f"--rho {a.rho:g}: a rolling resistance (a tangent), finite and 0 or more"
    if a.rest_speed is not None and not a.rest_speed >= 0:
        return (f"--rest-speed {a.rest_speed:g}: a speed in m/s, 0 or more (0: exactly at rest, "
                "inf: every disk)")
    if a.csv and (problem := output_problem(a.csv)):
        return f"--csv {a.csv}: {problem}"
    return None


def report(a):
    """The table and the counts of main, for the parsed arguments `a`; DataError or
    TrajectoryError (a sentence) for bad input."""
    if problem := option_problem(a):
        raise clogsim_data.DataError(problem)
    rows, read = [], 0
    for run in a.runs:
        if not os.path.isfile(os.path.join(run, "arches.jsonl")):
            print(f"clog_statics: {run} has no arches.jsonl: left out", file=sys.stderr)
            continue
        rows += clog_rows(run, a.gap, a.rho, a.rest_speed)
        read += 1
    if read == 0:
        raise clogsim_data.DataError("none of the runs has an arches.jsonl")
    rest = "default" if a.rest_speed is None else f"{a.rest_speed:g} m/s"
    print(f"gap {a.gap:g} of the smaller radius, rolling resistance {a.rho:g}, rest speed {rest}; "
          f"'unbalanced': disks in contact needing a residual above {UNBALANCED:g} of their weight")
    print("run | clog | t [s] | velocities | moving | at rest: in contact / free | unbalanced | "
          "residual [weights] | arch: moving, unbalanced of disks | largest residual of an arch "
          "disk | the same under any load")
    for r in rows:
        print(f"{r['run']} | {r['clog']} | {r['time']:.2f} | {'yes' if r['velocities'] else 'no'} | "
              f"{r['moving']} | {r['in_contact']} / "
              f"{r['free']} | {r['unbalanced']} | {r['residual_weights']:.3g} | "
              f"{r['arch_moving']}, {r['arch_unbalanced']} of {r['arch_disks']} | "
              f"{r['arch_residual']:.2g} | {r['arch_residual_alone']:.2g}"
              + (" | (no answer from HiGHS)" if r["failed"] else ""))
    found = [r for r in rows if r["found"] and not r["failed"]]
    failed = sum(1 for r in rows if r["failed"])
    still = [r for r in found if r["arch_moving"] == 0]
    held = sum(1 for r in still if r["arch_unbalanced"] == 0)
    alone = sum(1 for r in still if r["arch_unbalanced_alone"] == 0)
    whole = sum(1 for r in found if r["unbalanced"] == 0)
    print(f"{len(found)} clogs with an arch ({failed} more without an answer): "
          f"{len(found) - len(still)} with an arch disk moving; of the other {len(still)}, the arch "
          f"stands in {held} (in {alone} under some load from the disks touching it); every disk "
          f"at rest stands in {whole} of {len(found)}; "
          f"{sum(1 for r in found if r['velocities'])} of them with velocities"
          + (f"; {FALLBACKS[0]} problems solved only by a fallback solver" if FALLBACKS[0] else ""))
    if a.csv:
        try:
            with open(a.csv, "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["run"])
                w.writeheader()
                w.writerows(rows)
        except OSError as e:  # (checked before; this is a race or a full disk)
            raise clogsim_data.DataError(f"--csv {a.csv}: cannot be written ({e.strerror})")


def main():
    ap = argparse.ArgumentParser(prog="clogsim clog-statics", description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run folders with arches.jsonl and config.ini")
    ap.add_argument("--gap", type=float, default=1e-6,
                    help="contact: gap below this fraction of the smaller radius (default 1e-6, "
                         "edmd.contact_gap)")
    ap.add_argument("--rho", type=float, default=1e-4,
                    help="rolling resistance allowed in each torque balance (default 1e-4, "
                         "tan(edmd.support_angle))")
    ap.add_argument("--rest-speed", type=float,
                    help="a disk is at rest when its speed and rim speed are at most this [m/s] "
                         "(default: exactly 0 on edmd, every disk on box2d)")
    ap.add_argument("--csv", help="also write every row to this CSV file")
    a = ap.parse_args()
    try:
        report(a)
    except (clogsim_data.DataError, TrajectoryError) as e:
        sys.stderr.write(f"clog_statics: {e}\n")
        sys.exit(2)


if __name__ == "__main__":
    main()
