"""Drawing a clogsim silo: walls, disks, rotation marks, arches and their branch vectors.

Shared by `clogsim snapshot` (snapshot.py) and `clogsim movie` (movie.py), and importable by the
analysis scripts for drawing a silo. matplotlib with the Agg backend (Debian's
python3-matplotlib): no display is needed, and the same artists serve a PNG/SVG still and the
frames of a movie (updated in place, which is what makes a movie fast enough: the collections are
built once and only their offsets, angles and colours change from frame to frame).

Conventions
* Lengths in metres, in the silo's frame: the aperture line is y = 0, the axis x = 0.
* Disks are coloured by species (original blue, added orange). A short dark segment from the
  centre towards the rim, at the disk's angle, shows its rotation.
* A highlighted disk (the disks of an arch) gets a thick red rim.
* Branch vectors (the paper's Fig. 3, after Lozano et al., PRL 109, 068001 (2012)): from each arch
  disk's centre to its contact points with its neighbours in the arch, the end disks to the
  closest point of their hopper wall. theta at a disk is the angle swept counter-clockwise from
  the branch vector to its left neighbour to the one to its right neighbour, i.e. the angle on
  the aperture side, in [0, 360) degrees (the convention of core/arch_angles.hpp): 180 for a
  straight arch, more than 180 for a disk hanging below its neighbours (a weak point).
"""

from __future__ import annotations

import math
import os
import sys

# Debian's python3-matplotlib and python3-numpy live in /usr/lib/python3/dist-packages, which a
# python3 earlier on PATH (pyenv, a virtualenv) does not see: re-run the script under the system
# interpreter, or explain what to install.
_SYSTEM_PYTHON = "/usr/bin/python3"


def _ensure_modules():
    missing = []
    for name in ("numpy", "matplotlib"):
        try:
            __import__(name)
        except ImportError:
            missing.append(name)
    if not missing:
        return
    script = sys.argv[0] if sys.argv and sys.argv[0] else ""
    if (script.endswith(".py") and os.path.exists(script) and os.path.exists(_SYSTEM_PYTHON)
            and os.path.realpath(sys.executable) != os.path.realpath(_SYSTEM_PYTHON)
            and not os.environ.get("CLOGSIM_PY_REEXEC")):
        os.environ["CLOGSIM_PY_REEXEC"] = "1"
        os.execv(_SYSTEM_PYTHON, [_SYSTEM_PYTHON, os.path.abspath(script)] + sys.argv[1:])
    sys.stderr.write("clogsim: drawing needs " + ", ".join(missing) + " (Debian: python3-numpy"
                     " python3-matplotlib; run bash tools/install-deps.sh)\n")
    sys.exit(2)


_ensure_modules()

import clogsim_data as cd  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
matplotlib.rcParams.update(cd.REPRODUCIBLE_RC)
import matplotlib.patheffects as patheffects  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

SPECIES_COLOURS = {"original": "#3b75af", "added": "#ef8636"}
WALL_COLOUR = "#222222"
MARK_COLOUR = "#1a1a1a"
HIGHLIGHT_COLOUR = "#d62728"
BRANCH_COLOUR = "white"


class Silo:
    """The silo + hopper of geometry/silo.hpp, from a run's config.ini."""

    def __init__(self, width=1.0, total_height=6.36, hopper_height=1.36,
                 aperture_half_width=0.1495):
        self.width = width
        self.total_height = total_height
        self.hopper_height = hopper_height
        self.aperture_half_width = aperture_half_width

    @classmethod
    def from_config(cls, config: dict) -> "Silo":
        g = lambda k, d: float(config.get(k, d))  # noqa: E731
        return cls(g("silo.width", 1.0), g("silo.total_height", 6.36),
                   g("silo.hopper_height", 1.36), g("silo.aperture_half_width", 0.1495))

    def walls(self):
        """The four fixed walls as ((x0, y0), (x1, y1)), in SiloShape::walls() order (no lid)."""
        w, r, hh, h = 0.5 * self.width, self.aperture_half_width, self.hopper_height, \
            self.total_height
        return [((-w, h), (-w, hh)), ((-w, hh), (-r, 0.0)), ((r, 0.0), (w, hh)), ((w, hh),
                                                                                   (w, h))]

    def left_hopper(self):
        return self.walls()[1]

    def right_hopper(self):
        return self.walls()[2]


def draw_walls(ax, silo: Silo, linewidth=2.0):
    ax.add_collection(
        LineCollection(silo.walls(), colors=WALL_COLOUR, linewidths=linewidth, zorder=3,
                       capstyle="round"))


def closest_point_on_segment(p, a, b):
    ax_, ay = a
    bx, by = b
    dx, dy = bx - ax_, by - ay
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - ax_) * dx + (p[1] - ay) * dy) / L2))
    return (ax_ + t * dx, ay + t * dy)


def branch_vectors(silo: Silo, centres, radii, wall_contacts=None):
    """Per arch disk (left to right): (centre, left contact point, right contact point). Disk-disk
    contacts lie on the line of centres at the disk's radius; the end disks' wall contacts are
    `wall_contacts` (left, right) if given (arches.jsonl "wall_contacts"), otherwise the closest
    points of the hopper walls."""
    n = len(centres)
    out = []
    for i, (c, r) in enumerate(zip(centres, radii)):
        def towards(j):
            dx, dy = centres[j][0] - c[0], centres[j][1] - c[1]
            d = math.hypot(dx, dy) or 1.0
            return (c[0] + r * dx / d, c[1] + r * dy / d)

        if i > 0:
            left = towards(i - 1)
        elif wall_contacts:
            left = tuple(wall_contacts[0])
        else:
            left = closest_point_on_segment(c, *silo.left_hopper())
        if i < n - 1:
            right = towards(i + 1)
        elif wall_contacts:
            right = tuple(wall_contacts[1])
        else:
            right = closest_point_on_segment(c, *silo.right_hopper())
        out.append((c, left, right))
    return out


def branch_angle_deg(c, left, right):
    """theta: counter-clockwise from (left - c) to (right - c), in [0, 360)."""
    a1 = math.atan2(left[1] - c[1], left[0] - c[0])
    a2 = math.atan2(right[1] - c[1], right[0] - c[0])
    return math.degrees(a2 - a1) % 360.0


def record_angles(record: dict, n: int):
    """The branch-vector angles stored in an arches.jsonl record ("branch_angles_deg", or
    "angles"), one per arch disk, or None if the record has none in a form read here."""
    a = record.get("branch_angles_deg", record.get("angles"))
    if isinstance(a, dict):
        a = a.get("angles_deg", a.get("angles"))
    if isinstance(a, list) and len(a) == n:
        try:
            return [float(v if not isinstance(v, dict) else
                          v.get("angle_deg", v.get("theta", v.get("angle")))) for v in a]
        except (TypeError, ValueError):
            return None
    return None


class DiskLayer:
    """The disks of one panel: one EllipseCollection (circles in data units) for the bodies and a
    LineCollection for the rotation marks, built once and updated per frame."""

    def __init__(self, ax, radius, species, marks=True):
        self.ax = ax
        self.radius = np.asarray(radius, dtype=float)
        self.face = np.array([matplotlib.colors.to_rgba(SPECIES_COLOURS.get(s, "#888888"))
                              for s in species])
        n = len(self.radius)
        self.bodies = EllipseCollection(2 * self.radius, 2 * self.radius, np.zeros(n), units="xy",
                                        offsets=np.zeros((n, 2)), offset_transform=ax.transData,
                                        facecolors=self.face, edgecolors="none", zorder=2)
        ax.add_collection(self.bodies)
        self.marks = None
        if marks:
            self.marks = LineCollection(np.zeros((n, 2, 2)), colors=MARK_COLOUR, linewidths=0.8,
                                        zorder=2.5)
            ax.add_collection(self.marks)

    def update(self, x, y, angle=None, highlight=None, highlight_width=2.0):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        self.bodies.set_offsets(np.column_stack([x, y]))
        if highlight is not None and np.any(highlight):
            edges = np.zeros((len(x), 4))
            edges[highlight] = matplotlib.colors.to_rgba(HIGHLIGHT_COLOUR)
            self.bodies.set_edgecolors(edges)
            self.bodies.set_linewidths(np.where(highlight, highlight_width, 0.0))
        else:
            self.bodies.set_edgecolors("none")
            self.bodies.set_linewidths(0.0)
        if self.marks is not None:
            if angle is None:
                self.marks.set_segments([])
            else:
                a = np.asarray(angle, dtype=float)
                r = 0.85 * self.radius
                seg = np.stack([np.column_stack([x, y]),
                                np.column_stack([x + r * np.cos(a), y + r * np.sin(a)])], axis=1)
                self.marks.set_segments(seg)


def setup_axes(ax, silo: Silo, ylim=None, margin=0.04):
    """Equal aspect, no ticks, the silo's box (or `ylim`) in view."""
    w = 0.5 * silo.width
    y0, y1 = ylim if ylim else default_ylim(silo)
    ax.set_xlim(-w - margin, w + margin)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for s in ax.spines.values():
        s.set_visible(False)
    # The aperture line, where exits are counted.
    r = silo.aperture_half_width
    ax.plot([-r, r], [0, 0], color="#999999", linewidth=0.6, linestyle=(0, (2, 2)), zorder=1)
    draw_walls(ax, silo)


def draw_branch_vectors(ax, silo: Silo, centres, radii, angles=None, label=True, fontsize=8,
                        wall_contacts=None):
    """White segments from each arch disk's centre to its contact points, as in the paper's
    Fig. 3, and theta at each disk. `angles` (degrees, one per disk) are used if given, otherwise
    computed here. Returns the angles drawn."""
    bv = branch_vectors(silo, centres, radii, wall_contacts)
    if angles is None:
        angles = [branch_angle_deg(*b) for b in bv]
    segs = []
    for c, left, right in bv:
        segs.append([c, left])
        segs.append([c, right])
    lc = LineCollection(segs, colors=BRANCH_COLOUR, linewidths=1.6, zorder=4)
    lc.set_path_effects([patheffects.Stroke(linewidth=3.0, foreground="black"),
                         patheffects.Normal()])
    ax.add_collection(lc)
    if label:
        inner = list(range(1, len(bv) - 1))
        weakest = max(inner, key=lambda k: angles[k]) if inner else None
        for k, ((cx, cy), _, _) in enumerate(bv):
            colour = HIGHLIGHT_COLOUR if k == weakest and angles[k] > 180 else "black"
            txt = ax.text(cx, cy - 1.15 * radii[k], f"{angles[k]:.0f}°", ha="center", va="top",
                          fontsize=fontsize, zorder=5, color=colour)
            txt.set_path_effects([patheffects.withStroke(linewidth=2.5, foreground="white")])
    return angles


def new_figure(width_px: int, height_px: int, dpi: int = 100) -> Figure:
    """A figure of exactly width_px x height_px pixels (Agg canvas)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = Figure(figsize=(width_px / dpi, height_px / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def output_problem(path: str):
    """Why `path` cannot be written as a new file (its folder is missing, is a file, or is not
    writable; or it is a folder), or None: checked before anything is drawn."""
    folder = os.path.dirname(path) or "."
    if os.path.isdir(path):
        return "is a folder; give a file name"
    if not os.path.isdir(folder):
        return f"the folder '{folder}' " + ("is not a folder" if os.path.exists(folder)
                                            else "does not exist")
    if not os.access(folder, os.W_OK):
        return f"the folder '{folder}' is not writable"
    return None


# [px] the largest side of an image drawn here: libx264 encodes no frame wider or taller (and
# matplotlib's Agg draws none beyond 2^16), so a larger one is refused before it is drawn.
MAX_SIDE = 16384


def default_ylim(silo: Silo):
    """The vertical range [m] that shows the whole silo, and the exit just below it."""
    return (-0.25, silo.total_height + 0.02)


def ylim_problem(ylim, silo: Silo):
    """Why --ylim Y0 Y1 cannot be shown (not finite, not increasing, or none of the silo in it),
    or None."""
    y0, y1 = ylim
    if not (math.isfinite(y0) and math.isfinite(y1)):
        return "both ends must be finite numbers [m]"
    if not y0 < y1:
        return "the first end must be below the second"
    lo, hi = default_ylim(silo)
    if y1 <= lo or y0 >= hi:
        return f"shows none of the silo, which spans y = {lo:g} .. {hi:g} m"
    return None


def size_problem(width_px: float, height_px: float):
    """Why an image of this size is not drawn (larger than MAX_SIDE a side), or None."""
    if width_px > MAX_SIDE or height_px > MAX_SIDE:
        return (f"the image would be {math.ceil(width_px)}x{math.ceil(height_px)} pixels, "
                f"more than {MAX_SIDE} a side")
    return None


def even(n: float) -> int:
    """n rounded up to an even integer (video encoders want even sizes)."""
    k = int(math.ceil(n))
    return k + (k % 2)
