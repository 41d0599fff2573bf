"""Does a resting pile stand as a whole? The joint static equilibrium of every disk at rest.

Forces N >= 0 and T (|T| <= mu N) at every contact closer than gap * the smaller radius, equal and
opposite between two disks, must balance each disk's weight; each disk's torque balance is
relaxed to |sum T| <= rho sum N over its contacts (a rolling resistance rho; rho = 1e-4 is the
tolerance of the engine's single-contact support test, tan(edmd.support_angle)). A linear
feasibility problem (scipy's linprog, HiGHS), independent of the engine's GLPK test
(events/group_statics.cpp). Disks whose velocity and spin are exactly 0 (asleep in the
event-driven engine, or just placed at rest) count as at rest; the others move and are left out,
with the support they give.
Weights are proportional to the disk's area (uniform density), as in the experiment. A run
folder's walls are the silo's four fixed walls: its frames start at the opening (t = 0), once the
lid under the aperture is gone. Periodic scenes are not handled (no minimum image).

    python3 pile_statics.py SCENE.json                # the output of `clogsim simulate`
    python3 pile_statics.py RUN --times 0.59 0.69 ... # frames of RUN/trajectory.xyz (run --frames)

For each state it prints the disks at rest, their contacts, and whether they stand at each
contact gap (rows) and rolling resistance (columns); --brief, one line per state. Between two
states of a run it prints how far the disks moved, in units of their radius.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clogsim_data  # noqa: E402

if __name__ == "__main__":
    clogsim_data.ensure_scientific_python(__file__)
import numpy as np  # noqa: E402
from scipy.optimize import linprog  # noqa: E402
from scipy.sparse import lil_matrix  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

GAPS = (1e-6, 1e-5, 1e-4, 1e-3, 1e-2)
ROLLING = (1e-4, 1e-3, 1e-2, 1e-1)


def closest_on_segment(p, a, b):
    ab = b - a
    if not np.dot(ab, ab) > 0.0:  # a wall of zero length: its point
        return a
    t = np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0)
    return a + t * ab


def contacts(pos, rad, walls, gap, skin=0.0):
    """(a, b, normal on a from the contact): b = -1 for a wall or a corner. `skin`: the walls'
    own radius (Box2D's edges, box2d.edge_radius; 0 for the event-driven engine's)."""
    out = []
    for i in range(len(pos)):
        for a, b in walls:
            dr = pos[i] - closest_on_segment(pos[i], a, b)
            dist = np.linalg.norm(dr)
            if dist > 0.0 and dist - rad[i] - skin < gap * rad[i]:
                out.append((i, -1, dr / dist))
    tree = cKDTree(pos)
    for i, j in sorted(tree.query_pairs(2.0 * rad.max() * (1.0 + gap))):
        dr = pos[i] - pos[j]
        dist = np.linalg.norm(dr)
        if dist > 0.0 and dist - rad[i] - rad[j] < gap * min(rad[i], rad[j]):  # (as the engine)
            out.append((i, j, dr / dist))
    return out


def run_setup(run):
    """A run folder's config.ini (as a dict), its four silo walls and its friction."""
    from draw import Silo
    from trajectory import read_ini
    config = read_ini(os.path.join(run, "config.ini"))
    walls = [(np.array(p, float), np.array(q, float)) for p, q in Silo.from_config(config).walls()]
    return config, walls, float(config.get("material.friction", 0.5))


def balance_rows(cs, weight, up, mu, rho, slack=False):
    """The linear rows of the joint equilibrium (as events/group_statics.cpp builds them): unknowns
    N_c >= 0 and T_c per contact; per disk the force balance (equalities, weights in units of the
    largest) and the relaxed torque balance |sum T| <= rho sum N; per contact the cone
    |T| <= max(mu, rho) N. With `slack`, five more unknowns per disk after the contacts' (force
    residuals s_x+, s_x-, s_y+, s_y- and a torque excess u, all >= 0). Returns (A_eq, b_eq, A_ub,
    b_ub, bounds, w) for scipy's linprog, w the weights as scaled."""
    m, nc = len(weight), len(cs)
    cone = max(mu, rho)
    ncol = 2 * nc + (5 * m if slack else 0)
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
            ub[2 * d, 2 * c + 1] += 1.0  # sum T - rho sum N (- u) <= 0
            ub[2 * d, 2 * c] -= rho
            ub[2 * d + 1, 2 * c + 1] -= 1.0  # -sum T - rho sum N (- u) <= 0
            ub[2 * d + 1, 2 * c] -= rho
        ub[2 * m + 2 * c, 2 * c], ub[2 * m + 2 * c, 2 * c + 1] = -cone, 1.0
        ub[2 * m + 2 * c + 1, 2 * c], ub[2 * m + 2 * c + 1, 2 * c + 1] = -cone, -1.0
    if slack:
        for d in range(m):
            s = 2 * nc + 5 * d
            eq[2 * d, s], eq[2 * d, s + 1] = 1.0, -1.0
            eq[2 * d + 1, s + 2], eq[2 * d + 1, s + 3] = 1.0, -1.0
            ub[2 * d, s + 4] = -1.0
            ub[2 * d + 1, s + 4] = -1.0
    w = np.asarray(weight, float) / max(weight)
    beq = np.concatenate([wk * up for wk in w])
    bounds = [(0, None) if j % 2 == 0 else (None, None) for j in range(2 * nc)] + \
             ([(0, None)] * (5 * m) if slack else [])
    return eq.tocsr(), beq, ub.tocsr(), np.zeros(2 * m + 2 * nc), bounds, w


def stands(cs, weight, up, mu, rho):
    if len(cs) == 0:
        return len(weight) == 0
    A_eq, b_eq, A_ub, b_ub, bounds, _ = balance_rows(cs, weight, up, mu, rho)
    r = linprog(np.zeros(A_eq.shape[1]), A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq,
                bounds=bounds, method="highs")
    return r.status == 0


def table(label, pos, rad, walls, up, mu, moving, brief=False):
    rest = ~moving
    p, r = pos[rest], rad[rest]
    head = f"{label}: {rest.sum()} disks at rest, {moving.sum()} moving (left out)"
    if rest.sum() == 0:
        print(head)
        return
    if brief:  # the smallest gap at which it stands with rho = 1e-4, and the smallest rho at 1e-6
        gap = next((g for g in GAPS if stands(contacts(p, r, walls, g), r ** 2, up, mu, ROLLING[0])),
                   None)
        at_contact = contacts(p, r, walls, GAPS[0])
        rho = next((x for x in ROLLING if stands(at_contact, r ** 2, up, mu, x)), None)
        print(head + "; stands from gap " + (f"{gap:g} R" if gap else f"> {GAPS[-1]:g} R") +
              " (rho 1e-4), from rho " + (f"{rho:g}" if rho else f"> {ROLLING[-1]:g}") +
              " (gap 1e-6 R)")
        return
    print(head)
    print("  gap [R] | contacts | " + " | ".join(f"rho {x:g}" for x in ROLLING))
    for g in GAPS:
        cs = contacts(p, r, walls, g)
        cells = ["stands" if stands(cs, r ** 2, up, mu, x) else "no" for x in ROLLING]
        print(f"  {g:g} | {len(cs)} | " + " | ".join(cells))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("source", help="a scene JSON, or a run folder with trajectory.xyz")
    ap.add_argument("--times", type=float, nargs="*", help="frame times of a run folder [s]")
    ap.add_argument("--brief", action="store_true",
                    help="one line per state: the smallest gap (at rho 1e-4) and rho (at gap "
                         "1e-6 R) at which it stands")
    a = ap.parse_args()
    if os.path.isdir(a.source):
        from trajectory import read_trajectory
        _, walls, mu = run_setup(a.source)
        up = np.array([0.0, 1.0])
        frames = read_trajectory(os.path.join(a.source, "trajectory.xyz"))
        previous = None
        for f in frames:
            if a.times and not any(abs(f.time - t) < 1e-9 for t in a.times):
                continue
            pos = np.column_stack([f.x, f.y])
            if previous is not None:  # how far the disks moved since the previous state
                before = dict(zip(previous.ids, zip(previous.x, previous.y, previous.radius)))
                d = np.array([math.hypot(x - before[i][0], y - before[i][1]) / before[i][2]
                              for i, x, y in zip(f.ids, f.x, f.y) if i in before])
                print(f"  moved since t = {previous.time:g} s [R]: median {np.median(d):.2g}, "
                      f"90 % {np.percentile(d, 90):.2g}, largest {d.max():.2g}")
            previous = f
            moving = (np.array(f.vx) != 0) | (np.array(f.vy) != 0) | (np.array(f.omega) != 0)
            table(f"t = {f.time:g} s", pos, np.array(f.radius), walls, up, mu, moving, a.brief)
    else:
        s = json.load(open(a.source))
        walls = [(np.array(w["a"], float), np.array(w["b"], float)) for w in s["walls"]]
        g = np.array(s["gravity"], float)
        d = s["disks"]
        pos = np.array([[x["x"], x["y"]] for x in d])
        moving = np.array([bool(x["vx"] or x["vy"] or x["omega"]) for x in d])
        table(a.source, pos, np.array([x["radius"] for x in d]), walls, -g / np.linalg.norm(g),
              s["material"]["friction"], moving, a.brief)


if __name__ == "__main__":
    from trajectory import TrajectoryError
    try:
        main()
    except TrajectoryError as e:  # a damaged run folder: one sentence, not a traceback
        sys.exit(f"pile_statics: {e}")
