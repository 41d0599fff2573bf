"""Does a clog stand by statics? The least residual forces of each clogged state of a run.

For every record of RUN/arches.jsonl (every disk when the clog rule ended the clog, 5 s after the
last exit), the disks at rest are kept (velocity and spin exactly 0: the event-driven engine's
sleepers; records written before the velocities were take every disk at rest), the moving ones
left out with the support they give, and the least total residual force is found that, added to
contact forces inside the Coulomb cones, holds every disk at rest: per disk a
residual force (x, y) and a torque excess beyond a rolling resistance rho, their L1 total as
small as possible (a linear problem for scipy's HiGHS; the same rows as the engine's
pile_imbalance in events/group_statics.cpp, written again here so that each checks the other).
Contacts are the gaps below GAP times the smaller radius (the engine's edmd.contact_gap by
default), with the four silo walls (in a Box2D run, walls with Box2D's skin, box2d.edge_radius
of its config.ini); weights are proportional to the disk's area.

A disk that needs a residual above 1e-5 of its weight cannot stand where it is. Disks without any
contact are counted apart ("free": falling, re-injected, or rattling in a cage): they need their
whole weight and say nothing about the pile. What matters for the clog is whether the ARCH (the
disks the arch finder removed) and the disks near it stand.

    python3 clog_statics.py RUN [RUN ...] [--gap 1e-6] [--rho 1e-4] [--csv OUT.csv]

One line per clog: its time, the moving disks, the disks at rest with and without contacts, how
many need a residual (and the sum of all residuals in units of one large disk's weight), how many
of the arch's disks move and how many need a residual, and the distance from the arch to the
nearest disk that does, in large-disk radii.
"""
import argparse
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clogsim_data  # noqa: E402

if __name__ == "__main__":
    clogsim_data.ensure_scientific_python(__file__)
import numpy as np  # noqa: E402
from scipy.optimize import linprog  # noqa: E402
from scipy.sparse import lil_matrix  # noqa: E402

from pile_statics import contacts  # noqa: E402

UNBALANCED = 1e-5  # residual / own weight above which a disk cannot stand


def residuals(cs, weight, up, mu, rho):
    """Per disk, the least L1 residual (force x, y and torque excess) over its weight."""
    m, nc = len(weight), len(cs)
    cone = max(mu, rho)
    w = np.asarray(weight, float) / max(weight)
    ncol = 2 * nc + 5 * m  # N_c, T_c per contact; sx+, sx-, sy+, sy-, u per disk
    eq = lil_matrix((2 * m, ncol))
    ub = lil_matrix((2 * m + 2 * nc, ncol))
    for c, (a, b, n) in enumerate(cs):
        t = np.array([-n[1], n[0]])
        for sign, d in ((1.0, a), (-1.0, b)):
            if d < 0:
                continue
            for k in range(2):
                eq[2 * d + k, 2 * c] += sign * n[k]
                eq[2 * d + k, 2 * c + 1] += sign * t[k]
            ub[2 * d, 2 * c + 1] += 1.0  # sum T - rho sum N - u <= 0
            ub[2 * d, 2 * c] -= rho
            ub[2 * d + 1, 2 * c + 1] -= 1.0  # -sum T - rho sum N - u <= 0
            ub[2 * d + 1, 2 * c] -= rho
        ub[2 * m + 2 * c, 2 * c], ub[2 * m + 2 * c, 2 * c + 1] = -cone, 1.0
        ub[2 * m + 2 * c + 1, 2 * c], ub[2 * m + 2 * c + 1, 2 * c + 1] = -cone, -1.0
    for d in range(m):
        s = 2 * nc + 5 * d
        eq[2 * d, s], eq[2 * d, s + 1] = 1.0, -1.0
        eq[2 * d + 1, s + 2], eq[2 * d + 1, s + 3] = 1.0, -1.0
        ub[2 * d, s + 4] = -1.0
        ub[2 * d + 1, s + 4] = -1.0
    beq = np.concatenate([wk * up for wk in w])
    cost = np.concatenate([np.zeros(2 * nc), np.ones(5 * m)])
    bounds = [(0, None) if j % 2 == 0 else (None, None) for j in range(2 * nc)] + \
             [(0, None)] * (5 * m)
    r = linprog(cost, A_ub=ub.tocsr(), b_ub=np.zeros(2 * m + 2 * nc), A_eq=eq.tocsr(), b_eq=beq,
                bounds=bounds, method="highs")
    if r.status != 0:
        raise RuntimeError(f"clog_statics: the residual problem failed: {r.message}")
    slack = r.x[2 * nc:].reshape(m, 5).sum(axis=1)
    return slack / w  # over each disk's own weight


def clog_rows(run, gap, rho):
    from draw import Silo
    from trajectory import read_ini
    config = read_ini(os.path.join(run, "config.ini"))
    walls = [(np.array(p, float), np.array(q, float)) for p, q in Silo.from_config(config).walls()]
    mu = float(config.get("material.friction", 0.5))
    up = np.array([0.0, 1.0])
    engine = config.get("run.engine", "edmd")
    skin = float(config.get("box2d.edge_radius", 0.01)) if engine == "box2d" else 0.0
    rows = []
    with open(os.path.join(run, "arches.jsonl")) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                continue  # a truncated last line
            every = sorted(rec["all"], key=lambda d: d["id"])
            # at rest: velocity and spin exactly 0 (a sleeper); records without velocities
            # (clogsim before they were written) take every disk at rest
            rest = [d for d in every if not (d.get("vx", 0.0) or d.get("vy", 0.0) or
                                             d.get("omega", 0.0))]
            index = {d["id"]: k for k, d in enumerate(rest)}
            pos = np.array([[d["x"], d["y"]] for d in rest]).reshape(-1, 2)
            rad = np.array([d["radius"] for d in rest])
            cs = contacts(pos, rad, walls, gap, skin) if len(rest) else []
            touched = np.zeros(len(rest), bool)
            for a, b, _ in cs:
                touched[a] = True
                if b >= 0:
                    touched[b] = True
            res = residuals(cs, rad ** 2, up, mu, rho) if len(rest) else np.zeros(0)
            bad = touched & (res > UNBALANCED)
            arch_ids = [d["id"] for d in rec.get("disks", [])]
            arch = [index[i] for i in arch_ids if i in index]  # the arch's disks at rest
            big = max(d["radius"] for d in every)
            near = None
            if arch and bad.any():
                dist = np.linalg.norm(pos[bad][:, None, :] - pos[arch][None, :, :], axis=2)
                near = float(dist.min() / big)
            rows.append({
                "run": os.path.basename(os.path.normpath(run)),
                "engine": engine,
                "clog": rec.get("index"),
                "time": rec.get("time"),
                "found": bool(rec.get("found", bool(arch))),
                "disks": len(every),
                "moving": len(every) - len(rest),
                "in_contact": int(touched.sum()),
                "free": int((~touched).sum()),
                "contacts": len(cs),
                "unbalanced": int(bad.sum()),
                "residual_weights": float((res * rad ** 2)[touched].sum() / big ** 2),
                "arch_disks": len(arch_ids),
                "arch_moving": len(arch_ids) - len(arch),
                "arch_unbalanced": int(sum(bad[k] for k in arch)),
                "nearest_unbalanced_R": near,
            })
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("runs", nargs="+", help="run folders with arches.jsonl and config.ini")
    ap.add_argument("--gap", type=float, default=1e-6,
                    help="contact: gap below this fraction of the smaller radius (default 1e-6, "
                         "edmd.contact_gap)")
    ap.add_argument("--rho", type=float, default=1e-4,
                    help="rolling resistance allowed in each torque balance (default 1e-4, "
                         "tan(edmd.support_angle))")
    ap.add_argument("--csv", help="also write every row to this CSV file")
    a = ap.parse_args()
    rows, read = [], 0
    for run in a.runs:
        if not os.path.isfile(os.path.join(run, "arches.jsonl")):
            print(f"clog_statics: {run} has no arches.jsonl: left out", file=sys.stderr)
            continue
        rows += clog_rows(run, a.gap, a.rho)
        read += 1
    if read == 0:
        sys.exit("clog_statics: none of the runs has an arches.jsonl")
    print(f"gap {a.gap:g} of the smaller radius, rolling resistance {a.rho:g}; 'unbalanced': "
          f"disks in contact needing a residual above {UNBALANCED:g} of their weight")
    print("run | clog | t [s] | moving | at rest: in contact / free | unbalanced | "
          "residual [weights] | arch: moving, unbalanced | nearest unbalanced [R]")
    for r in rows:
        near = "-" if r["nearest_unbalanced_R"] is None else f"{r['nearest_unbalanced_R']:.2f}"
        print(f"{r['run']} | {r['clog']} | {r['time']:.2f} | {r['moving']} | {r['in_contact']} / "
              f"{r['free']} | {r['unbalanced']} | {r['residual_weights']:.3g} | "
              f"{r['arch_moving']}, {r['arch_unbalanced']} of {r['arch_disks']} | {near}")
    found = [r for r in rows if r["found"]]
    held = sum(1 for r in found if r["arch_unbalanced"] == 0)
    whole = sum(1 for r in found if r["unbalanced"] == 0)
    moving = sum(1 for r in found if r["arch_moving"] > 0)
    print(f"{len(found)} clogs with an arch: the arch's disks at rest stand in {held}, every disk "
          f"at rest in {whole}; an arch disk moves in {moving}")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["run"])
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
