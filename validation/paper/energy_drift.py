#!/usr/bin/env python3
"""Does energy drift into the packing? A check of whole runs of the experiment (issue 3: "no
drift of energy into the packing"), on either engine.

For each run folder given (written with `clogsim run ... --frames DT`), the mechanical energy of
all disks, E = sum of m v^2 / 2 + I omega^2 / 2 + m g y (m = areal density x pi r^2,
I = m r^2 / 2, density and g from the run's config.ini), is taken at every trajectory frame.
Between two consecutive frames with nothing of the protocol in between (no kick, no exit and its
re-injection, no firing of the clog rule, no whole second, where a disk waiting for a place may be
put in; each looked for within 1e-9 s of the stretch, its ends included) only the contacts act, and gravity, which keeps E. So E can only fall there, but for
the lifts of the event-driven engine (each adds at most m (2 lift_speed)^2 / 2) and round-off.

Prints, per run: the stretches checked, how many of them E rose in by more than 1e-12 of |E|
(round-off), the largest rise [J], the sum of the rises [J], and that sum over the energy the
kicks put in over the run on average (the kicks' count times sum_i <|J_i + J_global|^2> / (2 m_i),
from the kick law of config.ini: magnitudes uniform in [0, kick_max_impulse], so <|J|^2> =
J_max^2 / 3 for each of the two impulses; the global one scaled by m_i / m_o with
global_kick_velocity). Exit status 1 when that share exceeds --share (default 0.01: energy from
nowhere at a hundredth of the driving), 2 for a folder that cannot be read.
usage: /usr/bin/python3 energy_drift.py [--share S] RUN [RUN ...]"""
import argparse
import math
import os
import sys

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "py"))
import trajectory  # noqa: E402

ROUND_OFF = 1e-12  # relative to |E|
NEAR = 1e-9  # [s] an action this close to a stretch counts as in it


def masses(run, frame):
    density = run.setting("experiment.areal_density", 1.0)
    return [density * math.pi * r * r for r in frame.radius]


def energy(frame, m, g):
    e = 0.0
    for k in range(len(frame.ids)):
        inertia = 0.5 * m[k] * frame.radius[k] ** 2
        e += (0.5 * m[k] * (frame.vx[k] ** 2 + frame.vy[k] ** 2)
              + 0.5 * inertia * frame.omega[k] ** 2 + m[k] * g * frame.y[k])
    return e


def mean_kick_input(run, m):
    """The energy one kick puts into disks at rest, on average [J]."""
    j2 = run.setting("experiment.kick_max_impulse", 5e-5) ** 2 / 3.0
    glob = str(run.config.get("experiment.global_kick", "true")).lower() == "true"
    by_velocity = str(run.config.get("experiment.global_kick_velocity", "false")).lower() == "true"
    m_o = (run.setting("experiment.areal_density", 1.0) * math.pi
           * run.setting("experiment.original_radius", 0.065) ** 2)
    total = 0.0
    for mi in m:
        scale = (mi / m_o) ** 2 if by_velocity else 1.0
        total += (j2 + (scale * j2 if glob else 0.0)) / (2.0 * mi)
    return total


def check(path):
    """(stretches, rises, largest rise, sum of rises, kicks' input, share) of one run."""
    run = trajectory.load_run(path)
    frames = run.frames
    if len(frames) < 2:
        raise trajectory.TrajectoryError(f"{path}: fewer than two trajectory frames "
                                         "(run it with --frames DT)")
    period = run.setting("experiment.kick_period", 0.1)
    g = run.setting("experiment.gravity", 9.8)
    actions = sorted([t for t, _, _ in run.exits] + [float(a["time"]) for a in run.arches])
    m = masses(run, frames[0])
    e_prev = energy(frames[0], m, g)
    stretches = rises = 0
    largest = total = 0.0
    k_action = 0
    for a, b in zip(frames, frames[1:]):
        e = energy(b, m, g)
        while k_action < len(actions) and actions[k_action] < a.time - NEAR:
            k_action += 1
        acted = k_action < len(actions) and actions[k_action] <= b.time + NEAR
        # kicks at whole multiples of the period since the opening (none at 0), reports at whole
        # seconds
        first_kick = max(1, math.ceil((a.time - NEAR) / period))
        kicked = (first_kick * period <= b.time + NEAR
                  or max(1, math.ceil(a.time - NEAR)) <= b.time + NEAR)
        if not acted and not kicked:
            stretches += 1
            rise = e - e_prev
            if rise > ROUND_OFF * abs(e_prev):
                rises += 1
                largest = max(largest, rise)
                total += rise
        e_prev = e
    kicks = math.floor((frames[-1].time + NEAR) / period)
    driving = kicks * mean_kick_input(run, m)
    share = total / driving if driving > 0 else (0.0 if total == 0 else math.inf)
    return stretches, rises, largest, total, driving, share


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--share", type=float, default=0.01,
                    help="largest share of the kicks' input the rises may sum to (default 0.01)")
    ap.add_argument("runs", nargs="+", metavar="RUN")
    args = ap.parse_args()
    if not 0.0 <= args.share < math.inf:
        ap.error(f"--share {args.share} must be a finite number >= 0")
    print("| run | engine | stretches checked | E rose in | largest rise [J] | sum of rises [J] "
          "| kicks' input [J] | share | verdict |")
    print("|---|---|---|---|---|---|---|---|---|")
    bad = 0
    for path in args.runs:
        try:
            n, rises, largest, total, driving, share = check(path)
            engine = trajectory.load_run(path, frames=False).config.get("run.engine", "?")
        except (trajectory.TrajectoryError, KeyError, ValueError) as e:
            sys.stderr.write(f"energy_drift: {e}\n")
            return 2
        ok = share <= args.share
        bad += not ok
        print(f"| {path} | {engine} | {n} | {rises} | {largest:.3g} | {total:.3g} | "
              f"{driving:.3g} | {share:.3g} | {'ok' if ok else 'FAILS'} (<= {args.share:g}) |")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
