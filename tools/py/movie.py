"""clogsim movie RUN_DIR [RUN_DIR ...] --out FILE.mp4 [--fps N] [--from T] [--to T]

Renders the trajectory frames of one or more runs side by side (one panel each, labelled with r,
chi and the engine from summary.json / config.ini): the silo walls, the disks coloured by species
with a mark showing their rotation, the disks of every removed arch ringed in red in the frames of
the clog that preceded its removal (the last experiment.clog_time seconds before it, from
arches.jsonl), a clock, the exits so far per species and the running Q_tilde = original exits / t
(from egress.csv).

One trajectory frame is one movie frame: --fps N with frames every DT seconds plays at N * DT
times real time (e.g. --frames 0.04 and --fps 25: real time). Runs shown side by side must have
the same frame interval: they are refused otherwise (no resampling, which would show states that
were never simulated). Frames are drawn with matplotlib and piped as raw RGBA into Debian's
ffmpeg (libx264, yuv420p, even pixel sizes). Progress (frame k/n, ETA) goes to stderr.

With --out FILE.png the one frame at --from T is written as a PNG instead (no ffmpeg): a still
of the same layout.

Exit status 2 for bad input: a missing run folder, a run without trajectory or frames, a
damaged file of a run, --from after --to, a range outside the frames, runs with different frame
intervals, an --out not ending in .mp4, .m4v, .mov, .mkv or .png, --fps, --crf, --height or
--ylim out of range; 1 if ffmpeg is missing or fails.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import draw  # noqa: E402  (re-runs this script under the system python3 if matplotlib is missing)
from snapshot import arch_windows, highlighted  # noqa: E402
from trajectory import TrajectoryError, load_run  # noqa: E402

import numpy as np  # noqa: E402

EPS = 1e-6  # [s] frame times are compared to this tolerance
# The containers ffmpeg writes this H.264 stream into, found by the file name's extension (an
# --out without one, or "", failed in ffmpeg only once the frames were being rendered; .webm and
# .gif take no H.264), and the still.
MOVIE_EXTENSIONS = (".mp4", ".m4v", ".mov", ".mkv")
STILL_EXTENSION = ".png"


class UserError(Exception):
    pass


class Panel:
    """One run: its axes, disks and text, updated frame by frame."""

    def __init__(self, fig, run, rect_px, fig_px, header_px, ylim):
        self.run = run
        W, H = fig_px
        x0, y0, w, h = rect_px
        silo = draw.Silo.from_config(run.config)
        self.ax = fig.add_axes([x0 / W, y0 / H, w / W, h / H])
        draw.setup_axes(self.ax, silo, ylim)
        f0 = run.frames[0]
        self.layer = draw.DiskLayer(self.ax, f0.radius, f0.species)
        self.windows = arch_windows(run)
        cx = (x0 + 0.5 * w) / W
        top = (y0 + h + header_px) / H
        fig.text(cx, top - 8 / H, run.label(), ha="center", va="top", fontsize=11,
                 weight="bold")
        self.clock = fig.text(cx, top - 30 / H, "", ha="center", va="top", fontsize=10,
                              family="monospace")
        self.counts = fig.text(cx, top - 50 / H, "", ha="center", va="top", fontsize=9,
                               family="monospace")
        self.rate = fig.text(cx, top - 68 / H, "", ha="center", va="top", fontsize=9,
                             family="monospace")
        for dx, sp in ((-0.01, "original"), (0.01, "added")):
            fig.text(cx + dx, top - 86 / H, "\u25cf " + sp, ha="right" if dx < 0 else "left",
                     va="top", fontsize=9, color=draw.SPECIES_COLOURS[sp])
        fig.text(cx, top - 102 / H, "red rim: arch about to be removed", ha="center", va="top",
                 fontsize=8, color=draw.HIGHLIGHT_COLOUR)
        ex = run.exits
        self.exits_known = run.exits_known
        self.t_orig = np.array(sorted(t for t, _, s in ex if s == "original"))
        self.t_added = np.array(sorted(t for t, _, s in ex if s == "added"))

    def update(self, f):
        hl = highlighted(self.windows, f.time, f.ids)
        self.layer.update(f.x, f.y, f.angle, hl)
        self.clock.set_text(f"t = {f.time:6.2f} s")
        arch = "   arch!" if hl.any() else ""
        if not self.exits_known:  # no egress.csv: not "0 exits", which would read as a clog
            self.counts.set_text("exits: unknown (no egress.csv)")
            self.rate.set_text("Q~ = ?" + arch)
            return
        no = int(np.searchsorted(self.t_orig, f.time + EPS, side="right"))
        na = int(np.searchsorted(self.t_added, f.time + EPS, side="right"))
        self.counts.set_text(f"exits: {no} original, {na} added")
        q = f"{no / f.time:.2f} /s" if f.time > 0 else "-"
        self.rate.set_text(f"Q~ = {q}" + arch)


def frame_interval(run) -> float:
    dt = run.frame_interval
    if dt > 0:
        return dt
    if len(run.frames) > 1:
        return float(np.median(np.diff([f.time for f in run.frames])))
    return 0.0


def select(args):
    runs = []
    for path in args.runs:
        try:
            runs.append(load_run(path))
        except TrajectoryError as e:
            raise UserError(str(e)) from None
    for r in runs:
        if not r.exits_known:
            sys.stderr.write(f"clogsim movie: note: {r.path} has no egress.csv: its exits and "
                             "Q~ are shown as unknown\n")
    dts = [frame_interval(r) for r in runs]
    if any(abs(d - dts[0]) > 1e-9 * max(1.0, dts[0]) for d in dts):
        listed = ", ".join(f"{r.path}: {d:g} s" for r, d in zip(runs, dts))
        raise UserError("the runs have different frame intervals (" + listed + "); side by side "
                        "they would drift apart. Run them with the same --frames (frames are "
                        "not resampled)")
    first = max(r.frames[0].time for r in runs)
    last = min(r.frames[-1].time for r in runs)
    t0 = first if args.t_from is None else args.t_from
    t1 = last if args.t_to is None else args.t_to
    if t0 > t1:
        raise UserError(f"--from {t0:g} is after --to {t1:g}")
    if t0 < first - EPS or t1 > last + EPS:
        raise UserError(f"the range {t0:g} .. {t1:g} s is outside the frames, which cover "
                        f"{first:g} .. {last:g} s" + (" (in all runs)" if len(runs) > 1 else ""))
    sel = [[f for f in r.frames if t0 - EPS <= f.time <= t1 + EPS] for r in runs]
    n = min(len(s) for s in sel)
    if n == 0:
        raise UserError(f"no frame between {t0:g} and {t1:g} s (frames every {dts[0]:g} s)")
    return runs, [s[:n] for s in sel], dts[0]


def render(args) -> str:
    if problem := draw.output_problem(args.out):
        raise UserError(f"--out {args.out}: {problem}")
    if not args.out.lower().endswith(MOVIE_EXTENSIONS + (STILL_EXTENSION,)):
        raise UserError(f"--out {args.out or repr('')}: give a file name ending in "
                        f"{', '.join(MOVIE_EXTENSIONS)} (a movie) or {STILL_EXTENSION} (one "
                        "frame)")
    still = args.out.lower().endswith(STILL_EXTENSION)
    if still:
        # One frame of the movie as a PNG (lossless, no ffmpeg): the frame at --from.
        if args.t_from is None:
            raise UserError("--out FILE.png writes the one frame at --from T: give --from")
        if args.t_to is not None and abs(args.t_to - args.t_from) > EPS:
            raise UserError("--out FILE.png writes one frame: give --from T alone")
        args.t_to = args.t_from
    runs, frames, dt = select(args)
    if still and not frames[0]:
        raise UserError(f"no frame at t = {args.t_from:g} s (frames every {dt:g} s)")
    ffmpeg = shutil.which("ffmpeg") if not still else "-"
    if not ffmpeg:
        sys.stderr.write("clogsim movie: ffmpeg not found (Debian package ffmpeg; "
                         "bash tools/install-deps.sh installs it)\n")
        return ""
    silo = draw.Silo.from_config(runs[0].config)
    if args.ylim and (problem := draw.ylim_problem(args.ylim, silo)):
        raise UserError(f"--ylim {args.ylim[0]:g} {args.ylim[1]:g}: {problem}")
    ylim = tuple(args.ylim) if args.ylim else draw.default_ylim(silo)
    # Layout in pixels: per panel a header of text, then the silo at equal aspect.
    header, pad = 118, 8
    H = draw.even(args.height)
    ah = H - header - 2 * pad
    aw = ah * (silo.width + 0.08) / (ylim[1] - ylim[0])
    pw = max(aw + 2 * pad, 300)
    if problem := draw.size_problem(pw * len(runs), H):
        raise UserError(f"{problem}: show a longer range with --ylim Y0 Y1, a smaller --height "
                        "or fewer runs")
    W = draw.even(pw * len(runs))
    pw = W / len(runs)
    fig = draw.new_figure(W, H)
    fig.patch.set_facecolor("white")
    panels = [Panel(fig, r, (k * pw + 0.5 * (pw - aw), pad, aw, ah), (W, H), header, ylim)
              for k, r in enumerate(runs)]
    n = len(frames[0])
    if still:
        for p, fr in zip(panels, frames):
            p.update(fr[0])
        try:
            fig.savefig(args.out, dpi=fig.dpi)
        except OSError as e:  # (checked before drawing; this is a race or a full disk)
            raise UserError(f"--out {args.out}: cannot be written ({e.strerror})") from e
        return f"{args.out}: the frame at t = {frames[0][0].time:g} s, {W}x{H}"
    cmd = [ffmpeg, "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt",
           "rgba", "-s", f"{W}x{H}", "-r", str(args.fps), "-i", "-", "-c:v", "libx264", "-preset",
           "medium", "-crf", str(args.crf), "-pix_fmt", "yuv420p", "-movflags", "+faststart",
           args.out]
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    start = time.monotonic()
    last_report = 0.0
    tty = sys.stderr.isatty()
    try:
        for k in range(n):
            for p, fr in zip(panels, frames):
                p.update(fr[k])
            fig.canvas.draw()
            buf = fig.canvas.buffer_rgba()
            proc.stdin.write(memoryview(buf).tobytes())
            now = time.monotonic()
            if now - last_report > (0.5 if tty else 10.0) or k == n - 1:
                last_report = now
                el = now - start
                eta = el / (k + 1) * (n - k - 1)
                line = f"clogsim movie: frame {k + 1}/{n}  {el:5.0f} s elapsed  ETA {eta:5.0f} s"
                sys.stderr.write("\r" + line if tty else line + "\n")
                sys.stderr.flush()
        proc.stdin.close()
    except BrokenPipeError:
        pass
    err = proc.stderr.read().decode(errors="replace")
    rc = proc.wait()
    if tty:
        sys.stderr.write("\n")
    if rc != 0:
        sys.stderr.write(f"clogsim movie: ffmpeg failed ({rc}): {err.strip()[-2000:]}\n")
        return ""
    el = time.monotonic() - start
    t0, t1 = frames[0][0].time, frames[0][-1].time
    return (f"{args.out}: {n} frames, {W}x{H}, {args.fps:g} fps ({n / args.fps:.1f} s of video "
            f"for {t1 - t0:.2f} s simulated, frames every {dt:g} s), rendered in {el:.1f} s")


# What ffmpeg and libx264 take: outside these --fps and --crf failed in ffmpeg (NaN, inf, 1e-9
# fps) only once the frames were being rendered, or were clamped without a word (crf 100).
FPS_RANGE = (1e-3, 1e3)
CRF_RANGE = (0, 51)


def option_problem(args):
    """Why --fps, --crf or --height cannot make a movie, or None (checked before any frame)."""
    lo, hi = FPS_RANGE
    if not lo <= args.fps <= hi:  # (NaN fails this too)
        return f"--fps {args.fps:g}: frames per second from {lo:g} to {hi:g}"
    if not CRF_RANGE[0] <= args.crf <= CRF_RANGE[1]:
        return f"--crf {args.crf}: libx264's quality is from {CRF_RANGE[0]} to {CRF_RANGE[1]}"
    if args.height < 200:
        return "--height must be at least 200 pixels"
    if args.height > draw.MAX_SIDE:
        return f"--height {args.height}: at most {draw.MAX_SIDE} pixels (libx264's largest frame)"
    return None


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="clogsim movie", description=__doc__.split("\n\n")[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run folders with trajectory.xyz")
    p.add_argument("--out", required=True, metavar="FILE.mp4",
                   help="the movie: .mp4, .m4v, .mov or .mkv (or FILE.png: the one frame at "
                        "--from)")
    p.add_argument("--fps", type=float, default=25.0,
                   help="movie frames per second, 0.001 to 1000 (25)")
    p.add_argument("--from", dest="t_from", type=float, metavar="T", help="first time [s]")
    p.add_argument("--to", dest="t_to", type=float, metavar="T", help="last time [s]")
    p.add_argument("--height", type=int, default=960, help="movie height in pixels (960)")
    p.add_argument("--ylim", type=float, nargs=2, metavar=("Y0", "Y1"),
                   help="vertical range shown [m] (default: the whole silo)")
    p.add_argument("--crf", type=int, default=23,
                   help="x264 quality, 0 to 51, lower is better (23)")
    args = p.parse_args(argv)
    if problem := option_problem(args):
        sys.stderr.write(f"clogsim movie: {problem}\n")
        return 2
    try:
        summary = render(args)
    except (UserError, TrajectoryError) as e:
        sys.stderr.write(f"clogsim movie: {e}\n")
        return 2
    if not summary:
        return 1
    print(summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
