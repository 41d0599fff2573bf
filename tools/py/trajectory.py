"""Reading a clogsim run folder for drawing: trajectory.xyz and the files beside it.

trajectory.xyz is extended XYZ (the format is described in core/trajectory.hpp): per frame a count
line, a header line

    Lattice="W 0 0 0 H 0 0 0 D" Origin="-W/2 0 -D/2" pbc="F F F"
    Properties=species:S:1:pos:R:3:id:I:1:radius:R:1:angle:R:1:velo:R:2:omega:R:1 Time=t

and one line per disk. A run that was interrupted may end with a frame cut short; read_trajectory
leaves it out, as the C++ reader does (a frame is complete when its last line ends with a newline).
Anything malformed before the end raises TrajectoryError.

This module needs only the standard library (no numpy), so tests can import it anywhere.
"""

from __future__ import annotations

import csv
import io
import json
import os
import re
from dataclasses import dataclass, field

TRAJECTORY_FILE = "trajectory.xyz"


class TrajectoryError(Exception):
    """A trajectory or run folder that cannot be read."""


@dataclass
class Frame:
    time: float
    lattice: tuple  # (width, height) of the box [m]
    origin: tuple  # lower-left corner of the box [m]
    ids: list
    species: list  # "original" or "added"
    radius: list
    x: list
    y: list
    angle: list
    vx: list
    vy: list
    omega: list


_KEY_RE = re.compile(r'(\w+)=("([^"]*)"|(\S+))')


def parse_header(line: str) -> dict:
    """The key=value pairs of an extended-XYZ header line (quotes removed)."""
    out = {}
    for m in _KEY_RE.finditer(line):
        out[m.group(1)] = m.group(3) if m.group(3) is not None else m.group(4)
    return out


def _columns(props: str, line_no: int) -> dict:
    f = props.split(":")
    if len(f) % 3:
        raise TrajectoryError(f"trajectory line {line_no}: Properties= must be name:type:count")
    cols, at = {}, 0
    for k in range(0, len(f), 3):
        cols[f[k]] = (at, int(f[k + 2]))
        at += int(f[k + 2])
    for need in ("species", "pos", "id", "radius"):
        if need not in cols:
            raise TrajectoryError(f"trajectory line {line_no}: Properties= lacks {need}")
    cols["_count"] = (at, 0)
    return cols


def parse_trajectory(text: str) -> list:
    """Every complete frame of `text`, in order."""
    lines = text.split("\n")
    # The last element is what follows the last newline: an incomplete line (or "").
    complete = len(lines) - 1
    frames, i = [], 0
    while i < complete:
        count = lines[i].strip()
        if count == "" and i == complete - 1:
            break
        try:
            n = int(count)
        except ValueError:
            raise TrajectoryError(f"trajectory line {i + 1}: expected the number of disks, "
                                  f"found {lines[i][:40]!r}") from None
        if i + 2 + n > complete:
            break  # a frame cut short: the end of an interrupted run
        head = parse_header(lines[i + 1])
        if "Properties" not in head or "Time" not in head:
            raise TrajectoryError(f"trajectory line {i + 2}: no Properties= or Time=")
        cols = _columns(head["Properties"], i + 2)
        lat = [float(v) for v in head.get("Lattice", "0 0 0 0 0 0 0 0 0").split()]
        org = [float(v) for v in head.get("Origin", "0 0 0").split()]
        ncol = cols["_count"][0]
        rows = []
        for k in range(i + 2, i + 2 + n):
            tok = lines[k].split()
            if len(tok) != ncol:
                raise TrajectoryError(
                    f"trajectory line {k + 1}: expected {ncol} columns, found {len(tok)}")
            rows.append(tok)

        def col(name, comp=0, kind=float, default=0.0):
            if name not in cols:
                return [default] * n
            c = cols[name][0] + comp
            try:
                return [kind(r[c]) for r in rows]
            except ValueError as e:
                raise TrajectoryError(f"trajectory frame at line {i + 1}: {e}") from None

        frames.append(
            Frame(time=float(head["Time"]), lattice=(lat[0], lat[4]) if len(lat) == 9 else (0, 0),
                  origin=(org[0], org[1]) if len(org) >= 2 else (0, 0), ids=col("id", kind=int),
                  species=col("species", kind=str), radius=col("radius"), x=col("pos", 0),
                  y=col("pos", 1), angle=col("angle"), vx=col("velo", 0), vy=col("velo", 1),
                  omega=col("omega")))
        i += 2 + n
    return frames


def read_text(path: str, error=TrajectoryError, newline=None) -> str:
    """The whole of a text file (UTF-8). A file that is not text (binary, or damaged) or cannot be
    read raises `error` naming it, so that every reader of a run or sweep folder refuses it in one
    sentence instead of a traceback."""
    try:
        with open(path, encoding="utf-8", newline=newline) as f:
            return f.read()
    except UnicodeDecodeError as e:
        raise error(f"{path}: not a text file (byte {e.start} is not UTF-8)") from None
    except OSError as e:
        raise error(f"{path}: cannot be read ({e.strerror})") from None


def read_json(path: str, error=TrajectoryError):
    """The JSON value of a file (summary.json), or `error` naming the file and where it breaks."""
    try:
        return json.loads(read_text(path, error))
    except json.JSONDecodeError as e:
        raise error(f"{path}: not JSON ({e.msg}, line {e.lineno} column {e.colno}; "
                    "cut short?)") from None


def read_trajectory(path: str) -> list:
    return parse_trajectory(read_text(path))


def strip_ini_comment(line: str) -> str:
    """The line without its comment, by clogsim's rule (core/settings.cpp, comment_start): a
    comment starts at a '#' or ';' that begins the line or follows a blank, so "x = 3  # m" is 3
    and "out = runs/a#2" keeps its '#'."""
    for k, ch in enumerate(line):
        if ch in "#;" and (k == 0 or line[k - 1] in " \t"):
            return line[:k]
    return line


def read_ini(path: str, error=TrajectoryError) -> dict:
    """config.ini as {"section.key": "value"} (the format of `clogsim config`). A line that is
    neither a [section] nor name = value raises `error` naming the file and line, as clogsim's
    own reader does (core/settings.cpp): a damaged config.ini read as the defaults would give
    the answers of another experiment."""
    out, section = {}, ""
    for n, raw in enumerate(read_text(path, error).split("\n"), start=1):
        line = strip_ini_comment(raw).strip()
        if not line:
            continue
        if line.startswith("[") and line.endswith("]"):
            section = line[1:-1].strip()
        elif "=" in line and line.split("=", 1)[0].strip():
            k, v = line.split("=", 1)
            out[f"{section}.{k.strip()}" if section else k.strip()] = v.strip()
        else:
            raise error(f"{path}:{n}: expected 'name = value' or '[section]', got {line[:40]!r}")
    return out


EXIT_SPECIES = ("original", "added")


def read_exits(path: str, error=TrajectoryError) -> list:
    """The exits of egress.csv (header t,id,species) as (t, id, species), in file order.

    A last line without its newline is an unfinished write of an interrupted run and is left out,
    as parse_trajectory does, even when it parses: "12.34" cut from "12.3456" would be a wrong
    time, and a row cut before its species would be an exit of no species. Any other row that is
    not a time, an integer id and "original" or "added" raises `error` naming the file and line,
    so that a damaged file is not read as fewer or different exits."""
    lines = io.StringIO(read_text(path, error, newline=""), newline="").readlines()
    if lines and not lines[-1].endswith("\n"):
        lines.pop()
    reader = csv.DictReader(lines)
    if reader.fieldnames is None:
        return []  # empty: the run stopped before its header was written
    lacking = [c for c in ("t", "id", "species") if c not in reader.fieldnames]
    if lacking:
        raise error(f"{path}: missing column(s) {', '.join(lacking)}")
    exits = []
    for row in reader:
        species = (row["species"] or "").strip()
        try:
            t, i = float(row["t"]), int(row["id"])
        except (TypeError, ValueError):
            t = i = None
        if t is None or species not in EXIT_SPECIES:
            raise error(f"{path}, line {reader.line_num}: expected a time, an integer id and "
                        f"original or added, found {lines[reader.line_num - 1].rstrip()!r}")
        exits.append((t, i, species))
    return exits


@dataclass
class RunFolder:
    """Everything drawn from one run folder."""
    path: str
    config: dict
    summary: dict
    exits: list  # (t, id, species), in order
    arches: list  # the arches.jsonl records, in order
    frames: list = field(default_factory=list)
    exits_known: bool = True  # False without egress.csv: `exits` is then empty, not "none yet"

    def setting(self, key: str, default=None, kind=float):
        v = self.config.get(key)
        return default if v is None else kind(v)

    @property
    def frame_interval(self) -> float:
        return self.setting("run.frames", 0.0)

    @property
    def clog_time(self) -> float:
        return self.setting("experiment.clog_time", 5.0)

    def label(self) -> str:
        s, eng = self.summary, self.summary.get("engine", self.config.get("run.engine", "?"))
        chi = s.get("chi", self.setting("experiment.mixing_ratio", 0.0))
        r = s.get("r", self.setting("experiment.size_ratio", 1.0))
        if chi == 0:
            return f"pure (chi = 0), {eng}"
        return f"r = {r:g}, chi = {chi:g}, {eng}"


def load_run(path: str, frames: bool = True) -> RunFolder:
    """A run folder; raises TrajectoryError (with a sentence for the user) if it is not one."""
    if not os.path.isdir(path):
        raise TrajectoryError(f"{path}: no such run folder")
    cfg_path = os.path.join(path, "config.ini")
    if not os.path.exists(cfg_path):
        raise TrajectoryError(f"{path}: not a run folder (no config.ini)")
    config = read_ini(cfg_path)
    summary = {}
    if os.path.exists(os.path.join(path, "summary.json")):
        summary = read_json(os.path.join(path, "summary.json"))
        if not isinstance(summary, dict):
            raise TrajectoryError(f"{os.path.join(path, 'summary.json')}: not a JSON object")
    exits, exits_known = [], os.path.exists(os.path.join(path, "egress.csv"))
    if exits_known:
        exits = read_exits(os.path.join(path, "egress.csv"))
    arches = []
    if os.path.exists(os.path.join(path, "arches.jsonl")):
        # (clogsim_data imports this module)
        from clogsim_data import DataError, arch_record_problem, read_jsonl
        try:
            arches, _ = read_jsonl(os.path.join(path, "arches.jsonl"), arch_record_problem)
        except DataError as e:
            raise TrajectoryError(str(e))
    run = RunFolder(path=path, config=config, summary=summary, exits=exits, arches=arches,
                    exits_known=exits_known)
    if frames:
        tpath = os.path.join(path, TRAJECTORY_FILE)
        if not os.path.exists(tpath):
            raise TrajectoryError(f"{path}: no {TRAJECTORY_FILE} (run it with --frames DT)")
        run.frames = read_trajectory(tpath)
        if not run.frames:
            raise TrajectoryError(f"{tpath}: no complete frame")
    return run
