"""clogsim snapshot RUN_DIR (--arch K | --time T) [--out FILE.png|.svg] [--ylim Y0 Y1]

A still of one run: the silo walls, every disk coloured by species with a mark showing its
rotation, and

* --arch K: the K-th removed arch (line K of arches.jsonl, K = 1, 2, ...; its "index" is K-1) at
  the instant of its removal, its disks ringed in red with their branch vectors (white, from each
  centre to its contact points with its neighbours and, at the ends, the hopper walls) and the
  angle theta at each disk, as in the paper's Fig. 3. The positions of the other disks come from
  the record's "all" list when it has one; otherwise from the trajectory frame nearest to the
  removal (at or before it, if there is one: a frame at the removal instant is written before the
  arch is taken out), and the snapshot says so. The angles (and wall contact points) are the
  record's "branch_angles_deg" ("wall_contacts") when present, otherwise computed here with the
  same convention (tools/py/draw.py).
* --time T: the trajectory frame nearest to T (it must lie within half a frame interval of T);
  the disks of an arch removed later are ringed during the clog that preceded the removal.

Exit status 2 for bad input (a missing folder, no such arch, no frames where they are needed, a
damaged file of the run, a --time or --ylim that cannot be drawn).
"""

from __future__ import annotations

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import draw  # noqa: E402  (re-runs this script under the system python3 if matplotlib is missing)
import clogsim_data as cd  # noqa: E402
from trajectory import TRAJECTORY_FILE, TrajectoryError, load_run, read_trajectory  # noqa: E402

import numpy as np  # noqa: E402


class UserError(Exception):
    pass


def nearest_frame(frames, t, prefer_before=False):
    times = np.array([f.time for f in frames])
    if prefer_before:
        before = np.nonzero(times <= t + 1e-9)[0]
        if len(before):
            return frames[int(before[-1])]
    return frames[int(np.argmin(np.abs(times - t)))]


def n_original(run) -> int:
    n = int(run.setting("experiment.n_disks", 250))
    chi = run.setting("experiment.mixing_ratio", 0.0)
    return n - int(round(chi * n))


def arch_windows(run):
    """(start, end, ids) of every removed arch: its disks during the clog that preceded it."""
    out = []
    for rec in run.arches:
        ids = [d["id"] for d in rec.get("disks", [])]
        if ids:
            out.append((rec["time"] - run.clog_time, rec["time"], set(ids)))
    return out


def highlighted(windows, t, ids):
    on = set()
    for t0, t1, s in windows:
        if t0 - 1e-9 <= t <= t1 + 1e-9:
            on |= s
    return np.array([i in on for i in ids], dtype=bool)


def snapshot(args) -> str:
    if args.out and (problem := draw.output_problem(args.out)):
        raise UserError(f"--out {args.out}: {problem}")
    if args.time is not None and not (math.isfinite(args.time) and args.time >= 0):
        raise UserError(f"--time {args.time:g}: a time in seconds since the opening (finite, "
                        ">= 0)")  # (the nearest frame to NaN was the first)
    run = load_run(args.run, frames=False)
    silo = draw.Silo.from_config(run.config)
    if args.ylim and (problem := draw.ylim_problem(args.ylim, silo)):
        raise UserError(f"--ylim {args.ylim[0]:g} {args.ylim[1]:g}: {problem}")
    notes = []
    arch = None
    if args.arch is not None:
        k = args.arch
        if not run.arches:
            raise UserError(f"{args.run}: arches.jsonl has no arch (no clog was broken)")
        if not 1 <= k <= len(run.arches):
            raise UserError(f"--arch {k}: arches.jsonl has lines 1 .. {len(run.arches)}")
        rec = run.arches[k - 1]
        if not rec.get("disks"):
            raise UserError(f"--arch {k}: the clog at t = {rec['time']:.3f} s had no arch "
                            "(no wall-to-wall chain was found)")
        t = rec["time"]
        all_ = rec.get("all")
        if isinstance(all_, list) and all_ and all(("x" in d and "y" in d and "radius" in d)
                                                   for d in all_):
            all_ = sorted(all_, key=lambda d: d["id"])
            ids = [d["id"] for d in all_]
            no = n_original(run)
            species = [d.get("species", "original" if d["id"] < no else "added") for d in all_]
            x = [d["x"] for d in all_]
            y = [d["y"] for d in all_]
            radius = [d["radius"] for d in all_]
            angle = [d["angle"] for d in all_] if all("angle" in d for d in all_) else None
            tpath = os.path.join(args.run, TRAJECTORY_FILE)
            if angle is None and os.path.exists(tpath):
                frames = read_trajectory(tpath)
                if frames:
                    f = nearest_frame(frames, t, prefer_before=True)
                    angle = f.angle
                    notes.append("the record has no disk angles: the rotation marks are those of "
                                 f"the trajectory frame at t = {f.time:.3f} s")
            if angle is None:
                notes.append("no disk angles in the record: rotation marks left out")
        else:
            tpath = os.path.join(args.run, TRAJECTORY_FILE)
            if not os.path.exists(tpath):
                raise UserError(f"--arch {k}: arches.jsonl line {k} has the arch's disks only, "
                                f"not all positions, and {args.run} has no {TRAJECTORY_FILE} "
                                "(run it with --frames DT)")
            frames = read_trajectory(tpath)
            if not frames:
                raise UserError(f"{tpath}: no complete frame")
            f = nearest_frame(frames, t, prefer_before=True)
            ids, species, radius = f.ids, f.species, f.radius
            x, y, angle = list(f.x), list(f.y), f.angle
            notes.append(f"arches.jsonl line {k} lacks all disk positions: the other disks are "
                         f"from the trajectory frame at t = {f.time:.3f} s "
                         f"({f.time - t:+.3f} s from the removal)")
            # The arch's own disks at the removal instant, from the record.
            where = {i: n for n, i in enumerate(ids)}
            for d in rec["disks"]:
                x[where[d["id"]]], y[where[d["id"]]] = d["x"], d["y"]
        arch = rec
        hl = np.isin(np.array(ids), [d["id"] for d in rec["disks"]])
        title = (f"arch {k} removed at t = {t:.2f} s: {len(rec['disks'])} disks, "
                 f"{rec.get('n_added', 0)} added")
    else:
        run = load_run(args.run, frames=True)
        frames = run.frames
        first, last = frames[0].time, frames[-1].time
        dt = run.frame_interval or (frames[1].time - frames[0].time if len(frames) > 1 else 0)
        f = nearest_frame(frames, args.time)
        if abs(f.time - args.time) > 0.5 * dt + 1e-9:
            raise UserError(f"--time {args.time:g}: the trajectory has frames from {first:g} to "
                            f"{last:g} s every {dt:g} s")
        ids, species, radius, x, y, angle = f.ids, f.species, f.radius, f.x, f.y, f.angle
        t = f.time
        hl = highlighted(arch_windows(run), t, ids)
        title = f"t = {t:.2f} s"

    # Layout: full silo for --time, the hopper around the arch for --arch (or --ylim).
    if args.ylim:
        ylim = tuple(args.ylim)
    elif arch is not None:
        top = max(d["y"] for d in arch["disks"])
        ylim = (-0.3, max(1.0, top + 0.6))
    else:
        ylim = None
    xr = silo.width + 0.08
    yr = (ylim[1] - ylim[0]) if ylim else silo.total_height + 0.27
    width_in = 5.0 if arch is not None else 3.2
    height_in = width_in * yr / xr + 0.6
    out = args.out
    if not out:
        name = f"snapshot-arch-{args.arch}.png" if arch is not None else f"snapshot-t{t:g}.png"
        out = os.path.join(args.run, name)
    ext = os.path.splitext(out)[1].lower()
    if ext not in (".png", ".svg"):
        raise UserError(f"--out {out}: the file name must end in .png or .svg")
    dpi = 150 if ext == ".png" else 100
    if problem := draw.size_problem(width_in * dpi, height_in * dpi):
        raise UserError(f"{problem}: show a shorter range with --ylim Y0 Y1")
    fig = draw.new_figure(int(width_in * 100), int(height_in * 100), dpi=100)
    ax = fig.add_axes([0.02, 0.02, 0.96, 1 - 0.6 / height_in - 0.02])
    draw.setup_axes(ax, silo, ylim)
    layer = draw.DiskLayer(ax, radius, species, marks=angle is not None)
    layer.update(x, y, angle, hl)
    if arch is not None:
        centres = [(d["x"], d["y"]) for d in arch["disks"]]
        radii = [d["radius"] for d in arch["disks"]]
        stored = draw.record_angles(arch, len(centres))
        if stored is None:
            notes.append("angles computed here (the record has no 'branch_angles_deg')")
        walls = arch.get("wall_contacts")
        walls = walls if isinstance(walls, list) and len(walls) == 2 else None
        angles = draw.draw_branch_vectors(ax, silo, centres, radii, stored, wall_contacts=walls)
        inner = angles[1:-1]
        if inner:
            title += f", largest inner theta {max(inner):.0f}°"
    fig.text(0.5, 1 - 0.12 / height_in, run.label(), ha="center", va="top", fontsize=10,
             weight="bold")
    fig.text(0.5, 1 - 0.34 / height_in, title, ha="center", va="top", fontsize=9)

    try:
        fig.savefig(out, dpi=dpi, metadata=cd.NO_DATE[ext[1:]])
    except OSError as e:  # (checked before drawing; this is a race or a full disk)
        raise UserError(f"--out {out}: cannot be written ({e.strerror})") from e
    for n in notes:
        sys.stderr.write(f"clogsim snapshot: note: {n}\n")
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="clogsim snapshot", description=__doc__.split("\n\n", 1)[1].strip(),
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", metavar="RUN_DIR", help="a run folder (clogsim run --out)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--arch", type=int, metavar="K", help="the K-th removed arch (1, 2, ...)")
    g.add_argument("--time", type=float, metavar="T", help="the frame at T seconds")
    p.add_argument("--out", metavar="FILE", help="FILE.png or FILE.svg (default: in RUN_DIR)")
    p.add_argument("--ylim", type=float, nargs=2, metavar=("Y0", "Y1"),
                   help="vertical range shown [m]")
    args = p.parse_args(argv)
    try:
        out = snapshot(args)
    except (UserError, TrajectoryError) as e:
        sys.stderr.write(f"clogsim snapshot: {e}\n")
        return 2
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
