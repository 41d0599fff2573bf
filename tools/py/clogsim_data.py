"""Loading and statistics helpers shared by `clogsim analyze` and `clogsim crosscheck`.

A sweep folder DIR (written by `clogsim sweep`) holds

    DIR/results.csv   one row per run: engine,r,chi,realization,seed,Q,Q_tilde,exits_original,
                      exits_added,arches_removed,added_per_arch,events,escapes,max_overlap,
                      max_outside,arches_not_found,wall_seconds (read by name: older tables
                      with fewer columns are read as well)
    DIR/runs/<engine>_r<r>_chi<chi>_<i>/   the run folders (config.ini, egress.csv,
                      arches.jsonl, summary.json)

Run folders are matched to rows by parsing their names (engine, r, chi, realization), so the
way r and chi are printed in a name does not matter.

Definitions used throughout:

* Q_P is the median Q of the pure system (the rows with chi = 0, whatever their r).
* The gaps of a run are the time lapses between consecutive exits of *original* disks
  (egress.csv, species "original"), each cut where the 5 s clog rule removed an arch
  (removal_times: the instants of the records of arches.jsonl, found from egress.csv and
  experiment.clog_time, so also for runs whose arches.jsonl was not kept, less the firings whose
  record says the finder found no arch, after which nothing was removed and the clog went on):
  the removal ends the clog, as in the paper, whose survival
  function "is zero for dt > 5 s" because of it. (Measured from exit to exit, a removed clog read
  5 s plus the refill, and clogs removed in a row merged into one gap of up to 15 s.) Gaps are
  rounded to 1 ns, so that a clog cut at 5 s reads 5 s and not 4.9999999999999964 s. The time
  before the first of these instants and after the last are not gaps. In a mixed system added
  exits also restart the clog clock, so a gap with added exits in it can exceed 5 s. Gaps are
  pooled over realizations by concatenation (never across runs).
* The survival function of gaps g_1..g_n is P(dt >= tau) = #{g_i >= tau} / n.
* Box-plot whiskers are at the 0.065 % and 99.35 % quantiles (the paper's Fig. 2); quantiles are
  numpy's default (linear interpolation between order statistics).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
import sys
from dataclasses import dataclass, field

# Debian's python3-numpy, -scipy and -matplotlib live in /usr/lib/python3/dist-packages, which a
# python3 earlier on PATH (pyenv, a virtualenv) does not see: fall back to the system interpreter.
SYSTEM_PYTHON = "/usr/bin/python3"
REQUIRED_MODULES = ("numpy", "scipy", "matplotlib")

# [deg] an arch whose largest inner branch-vector angle exceeds this is "weak" (the paper's
# Fig. 3): the threshold of the "weak" flag that core/arch_angles.hpp writes to arches.jsonl.
WEAK_ANGLE = 180.0


def ensure_scientific_python(script: str) -> None:
    """Make sure numpy, scipy and matplotlib import; otherwise re-run `script` (with the same
    arguments) under the system python3, or exit 2 with a message naming the packages."""
    import importlib.util
    missing = [name for name in REQUIRED_MODULES if importlib.util.find_spec(name) is None]
    if not missing:
        return
    # No loop: once running as the system python3, a missing module is reported below.
    if (os.path.exists(SYSTEM_PYTHON) and
            os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON)):
        os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON, os.path.abspath(script)] + sys.argv[1:])
    sys.stderr.write("clogsim: the Python analysis needs " + ", ".join(missing) +
                     " (Debian: python3-numpy python3-scipy python3-matplotlib; "
                     "run bash tools/install-deps.sh)\n")
    sys.exit(2)


class DataError(Exception):
    """A sweep folder that cannot be analysed (missing, empty, malformed): exit status 2."""


class NoFinishedRuns(DataError):
    """A sweep folder whose results.csv has no row yet (its sweep is still running)."""


# The contact engines clogsim runs (run.engine, tools/configuration.cpp): a results.csv row of
# any other engine is refused (it was analysed as one more engine, with figures of its own).
ENGINES = ("box2d", "edmd")

RESULT_COLUMNS = ("engine", "r", "chi", "realization", "seed", "Q", "Q_tilde", "exits_original",
                  "exits_added", "arches_removed", "added_per_arch", "wall_seconds", "events")
_FLOAT_COLUMNS = ("r", "chi", "Q", "Q_tilde", "added_per_arch", "wall_seconds")
_INT_COLUMNS = ("realization", "seed", "exits_original", "exits_added", "arches_removed",
                "events")


def _number(text: str, kind):
    text = text.strip()
    if text == "" or text.lower() in ("nan", "null", "none"):
        return math.nan if kind is float else None
    if kind is int:
        try:
            return int(text)  # exact, also for 64-bit seeds
        except ValueError:
            return int(float(text))
    return kind(text)


@dataclass
class Run:
    """One row of results.csv, with its run folder (None if it is missing)."""
    engine: str
    r: float
    chi: float
    realization: int
    seed: int | None
    Q: float
    Q_tilde: float
    exits_original: int | None
    exits_added: int | None
    arches_removed: int | None
    added_per_arch: float
    wall_seconds: float
    events: int | None
    folder: str | None = None
    _gaps: object = field(default=None, repr=False)
    _arches: object = field(default=None, repr=False)

    @property
    def pure(self) -> bool:
        return self.chi == 0.0

    def gaps(self):
        """The gaps between consecutive exits of original disks [s], cut where the clog rule
        fired (original_gaps; numpy array); none if egress.csv is missing or holds fewer exits
        than results.csv counts (the clog rule would be read as firing every 5 s after its end)."""
        if self._gaps is None:
            self._gaps = original_gaps(self.folder) if self.has_exits() else _empty()
        return self._gaps

    def has_exits(self) -> bool:
        """Whether its folder holds every exit results.csv counts (egress.csv there, not cut
        short): what the gaps, long_clogs and flowing_rate of the run need."""
        return bool(self.folder) and not any(w.startswith("egress.csv") for w in self.lacking())

    def egress_rows(self) -> int | None:
        """The exits that egress.csv holds (None without it)."""
        if not self.folder or not os.path.isfile(os.path.join(self.folder, "egress.csv")):
            return None
        return int(read_egress(self.folder)[0].size)

    def lacking(self) -> list:
        """What of its data is not there: ["run folder"], or the files of it that are missing
        (egress.csv: the gaps, arches.jsonl: the arches), or "egress.csv (N of M exits)" when it
        holds fewer exits than results.csv counts; [] if all is there."""
        if not self.folder:
            return ["run folder"]
        out = [f for f in ("egress.csv", "arches.jsonl")
               if not os.path.isfile(os.path.join(self.folder, f))]
        counted = (self.exits_original or 0) + (self.exits_added or 0)
        rows = self.egress_rows()
        if rows is not None and self.exits_original is not None and rows < counted:
            out.append(f"egress.csv ({rows} of {counted} exits)")
        return out

    def arches(self) -> list:
        """The removed arches (found ones only), as dicts from arches.jsonl."""
        if self._arches is None:
            self._arches = read_arches(self.folder) if self.folder else []
        return self._arches


def _empty():
    import numpy as np
    return np.zeros(0)


_RUN_NAME = re.compile(r"^(?P<engine>.+)_r(?P<r>[^_]+)_chi(?P<chi>[^_]+)_(?P<i>\d+)$")


def key(engine: str, r: float, chi: float, realization: int):
    """A lookup key robust to how r and chi were printed."""
    return (engine, round(float(r), 9), round(float(chi), 9), int(realization))


def index_run_folders(runs_dir: str) -> dict:
    """{key(engine, r, chi, i): folder} for the folders of runs_dir named like run folders."""
    found = {}
    if not os.path.isdir(runs_dir):
        return found
    for name in sorted(os.listdir(runs_dir)):
        m = _RUN_NAME.match(name)
        path = os.path.join(runs_dir, name)
        if not m or not os.path.isdir(path):
            continue
        try:
            k = key(m["engine"], float(m["r"]), float(m["chi"]), int(m["i"]))
        except ValueError:
            continue
        found[k] = path
    return found


def load_sweep(directory: str) -> list[Run]:
    """The runs of a sweep folder (results.csv joined with the run folders).

    Raises DataError for a missing folder, a missing or empty results.csv, missing columns, or
    a row of an engine clogsim does not have (ENGINES)."""
    if not os.path.isdir(directory):
        raise DataError(f"{directory}: no such folder")
    path = os.path.join(directory, "results.csv")
    if not os.path.isfile(path):
        raise DataError(f"{directory}: no results.csv (is it a `clogsim sweep` output folder?)")
    from trajectory import read_text
    text = read_text(path, DataError, newline="")
    # clogsim writes results.csv whole (a rename), each row with its end of line: a row without
    # one, or shorter or longer than the header, is a file cut short or damaged, not an older
    # table (whose header is as short as its rows).
    if text and not text.endswith(("\n", "\r")):
        raise DataError(f"{path}, line {len(text.splitlines())}: no end of line (the file is "
                        "cut short)")
    reader = csv.DictReader(io.StringIO(text, newline=""))
    try:
        columns = reader.fieldnames or []
        lacking = [c for c in ("engine", "r", "chi", "realization", "Q", "Q_tilde")
                   if c not in columns]
        if lacking:
            raise DataError(f"{path}: missing column(s) {', '.join(lacking)}")
        rows = [(reader.line_num, row) for row in reader]
    except csv.Error as e:
        raise DataError(f"{path}, line {reader.line_num}: {e}") from None
    folders = index_run_folders(os.path.join(directory, "runs"))
    runs = []
    for n, row in rows:
        width = sum(v is not None for k, v in row.items() if k is not None) + len(row.get(None, []))
        if width != len(columns):
            raise DataError(f"{path}, line {n}: {width} fields where the header has "
                            f"{len(columns)} (the file is cut short or damaged)")
        values = {}
        try:
            for c in RESULT_COLUMNS:
                text = row.get(c)
                if c == "engine":
                    values[c] = (text or "").strip()
                elif c in _FLOAT_COLUMNS:
                    values[c] = _number(text, float) if text is not None else math.nan
                else:
                    values[c] = _number(text, int) if text is not None else None
        except ValueError as e:
            raise DataError(f"{path}, line {n}: {e}") from None
        if not values["engine"] or values["realization"] is None:
            raise DataError(f"{path}, line {n}: no engine or realization")
        if values["engine"] not in ENGINES:
            raise DataError(f"{path}, line {n}: unknown engine '{values['engine']}' (clogsim's "
                            f"engines are {', '.join(ENGINES)})")
        run = Run(**values)
        run.folder = folders.get(key(run.engine, run.r, run.chi, run.realization))
        runs.append(run)
    if not runs:
        raise NoFinishedRuns(f"{path}: no results (no finished run yet)")
    return runs


def lacking_note(runs) -> list:
    """Report lines (Markdown) naming the runs of results.csv whose folder or data files are
    missing, whose gaps or arches are then left out (the flow rates come from results.csv); [] if
    none is."""
    short = [(x, what) for x in runs if (what := x.lacking())]
    if not short:
        return []
    listed = "; ".join(f"{x.engine} r={x.r:g} chi={x.chi:g} #{x.realization}: "
                       f"{', '.join(what)}" for x, what in short[:10])
    return [f"**{len(short)} run(s) lack data** under runs/ (left out: the gaps of a run without "
            "egress.csv or with fewer exits in it than counted, the arches of one without "
            "arches.jsonl; flow rates come from results.csv): " + listed
            + (" ..." if len(short) > 10 else ""), ""]


def read_egress(folder: str):
    """(times, species) of egress.csv, as numpy arrays, in file order. The unfinished last line
    of an interrupted run (no newline) is left out; any other malformed row raises DataError
    (trajectory.read_exits)."""
    import numpy as np
    from trajectory import read_exits
    path = os.path.join(folder, "egress.csv")
    if not os.path.isfile(path):
        return np.zeros(0), np.array([], dtype=object)
    exits = read_exits(path, error=DataError)
    return (np.asarray([t for t, _, _ in exits], dtype=float),
            np.asarray([s for _, _, s in exits], dtype=object))


def clog_time_of(folder: str) -> float:
    """experiment.clog_time [s] of a run (its config.ini; the paper's 5 s if it has none)."""
    from trajectory import read_ini
    path = os.path.join(folder, "config.ini")
    config = read_ini(path, DataError) if os.path.isfile(path) else {}
    return float(config.get("experiment.clog_time", 5.0))


def clog_rule_times(folder: str):
    """The times [s] since the opening at which the clog rule fired in one run, from egress.csv
    alone: the clock starts at the opening and restarts at every exit (either species) and at
    every firing, and the rule fires once it reads clog_time (core/experiment.cpp), up to the
    run's duration (summary.json). The same instants as the records of arches.jsonl (to 1e-9 s;
    tested), also for runs whose arches.jsonl was not kept."""
    import numpy as np
    t, _ = read_egress(folder)
    clog = clog_time_of(folder)
    end = float(read_summary(folder).get("duration", t.max() if t.size else 0.0))
    # An exit at the very instant the clock reads clog_time comes first and stops the firing, and
    # so does the end of the run (the loop ends before the check): strict, to 1e-9 s.
    fired, last = [], 0.0
    for e in list(np.sort(t)) + [end]:
        while e - (last + clog) > 1e-9:
            last += clog
            fired.append(last)
        last = e
    return np.asarray(fired, dtype=float)


def removal_times(folder: str):
    """The firings of the clog rule (clog_rule_times) that removed an arch: a firing whose record
    in arches.jsonl has "found": false is left out, since the finder found no arch there, nothing
    was removed and the clog went on (a frozen pile fires the rule every clog_time to the end of
    the run). A run without arches.jsonl counts every firing, unless its summary.json counts
    misses ("arches_not_found"), which only arches.jsonl can place: DataError. So does a record
    of a miss that matches no firing (to 1e-6 s): the two files do not belong together."""
    import numpy as np
    fired = clog_rule_times(folder)
    path = os.path.join(folder, "arches.jsonl")
    if not os.path.isfile(path):
        if read_summary(folder).get("arches_not_found"):
            raise DataError(f"{folder}: summary.json counts firings of the clog rule that found "
                            "no arch, and arches.jsonl, which says which, is missing")
        return fired
    records, _ = read_jsonl(path)
    missed = [float(r["time"]) for r in records if r.get("found") is False]
    keep = np.ones(fired.size, dtype=bool)
    for m in missed:
        near = np.flatnonzero(np.abs(fired - m) < 1e-6)
        if near.size != 1:
            raise DataError(f"{path}: the record of a miss at t = {m!r} s matches "
                            f"{near.size} firings of the clog rule found from egress.csv")
        keep[near[0]] = False
    return fired[keep]


def original_gaps(folder: str):
    """Gaps [s] between consecutive exits of original disks in one run, cut where the clog rule
    removed an arch (module docstring), rounded to 1 ns."""
    import numpy as np
    t, s = read_egress(folder)
    t = np.sort(np.concatenate([t[s == "original"], removal_times(folder)]))
    return np.round(np.diff(t), 9) if t.size >= 2 else np.zeros(0)


def clog_intervals(folder: str):
    """The stretches without exits in one run, as (length [s], ended by "exit", "rule" or
    "end"): from the opening, between consecutive instants among the exits (either species) and
    the arch removals (removal_times), lengths rounded to 1 ns as the gaps are. One an exit
    ended broke by itself, under the kicks; "rule": the clog rule removed its arch; "end": the
    last stretch, cut by the end of the run (duration, summary.json), still running then."""
    t, _ = read_egress(folder)
    ends = sorted([(x, "exit") for x in t] + [(x, "rule") for x in removal_times(folder)])
    out, last = [], 0.0
    for x, kind in ends:
        out.append((round(x - last, 9), kind))
        last = x
    end = float(read_summary(folder).get("duration", last))
    if round(end - last, 9) > 0.0:
        out.append((round(end - last, 9), "end"))
    return out


def long_clogs(folder: str, at_least: float = 1.0):
    """(clogs of at least `at_least` s that ended, how many of them an exit ended) in one run:
    the intervals of clog_intervals that long, less the one still running at the end of the run
    (neither broken nor removed: censored)."""
    long = [kind for length, kind in clog_intervals(folder)
            if length >= at_least and kind != "end"]
    return len(long), long.count("exit")


def broken_share(folder: str, at_least: float = 1.0) -> float:
    """The share of a run's ended clogs of at least `at_least` s that an exit ended, under the
    kicks (long_clogs); nan without any."""
    long, broke = long_clogs(folder, at_least)
    return broke / long if long else math.nan


def removal_outcomes(folder: str, species=None):
    """(released, failed, exits per release) of the arch removals of one run (removal_times),
    counting the exits of `species` ("original", "added", or None for either) between each
    removal and the next (or the end of the run): a removal released the flow when at least one
    such exit came before the next removal, and failed when none did and a next removal came
    (the disks above re-jammed at once, or the chain removed was not the one that blocked). The
    last removal, with no removal after it, counts as released if such an exit followed it and
    as neither otherwise. Exits per release: their mean over the released removals (nan if
    none)."""
    import numpy as np
    t, s = read_egress(folder)
    t = np.sort(t if species is None else t[s == species])
    removals = removal_times(folder)
    released = failed = 0
    exits = []
    for k, x in enumerate(removals):
        following = removals[k + 1] if k + 1 < removals.size else math.inf
        n = int(((t > x) & (t < following)).sum())
        if n:
            released += 1
            exits.append(n)
        elif following < math.inf:
            failed += 1
    return released, failed, (sum(exits) / len(exits) if exits else math.nan)


def flowing_rate(folder: str) -> float:
    """Exits of original disks per second while grains flow: over the exit-to-exit intervals
    shorter than 1 s, rounded to 1 ns as the gaps are (which leaves out clogs and the refill
    after a removal); nan without any."""
    t, species = read_egress(folder)
    t = sorted(t[species == "original"])
    short = [b - a for a, b in zip(t, t[1:]) if round(b - a, 9) < 1.0]
    return len(short) / sum(short) if short and sum(short) > 0 else math.nan


def read_jsonl(path: str, problem=None):
    """The records (JSON objects) of a JSON-lines file (arches.jsonl) and whether its last line
    was cut short. Only an unfinished last line (no newline after it: a run killed mid-write) is
    left out; any other line that is not a JSON object, or a record in which problem(record)
    finds something wrong (a sentence, None if nothing), raises DataError naming the line."""
    from trajectory import read_text
    lines = read_text(path, DataError).split("\n")
    records, cut_short = [], False
    for n, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            if n < len(lines):
                raise DataError(f"{path}, line {n}: not a JSON record")
            cut_short = True
            continue
        if not isinstance(record, dict):
            raise DataError(f"{path}, line {n}: not a JSON object")
        if problem and (why := problem(record)):
            raise DataError(f"{path}, line {n}: {why}")
        records.append(record)
    return records, cut_short


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def disks_problem(record: dict, key: str, required: bool = False):
    """What is wrong with the list of disks record[key] of an arches.jsonl record ("disks", the
    arch; "all", every disk): each must be an object with an integer id >= 0 and finite x, y
    and radius > 0 (as clogsim writes them). None if nothing is (or if the key is absent and not
    required)."""
    if key not in record:
        return f'no "{key}" list' if required else None
    disks = record[key]
    if not isinstance(disks, list):
        return f'"{key}" is not a list'
    for k, d in enumerate(disks):
        if not isinstance(d, dict):
            return f'"{key}"[{k}] is not a JSON object'
        i = d.get("id")
        if not isinstance(i, int) or isinstance(i, bool) or i < 0:
            return f'"{key}"[{k}]: the id {i!r} is not a whole number >= 0'
        for c in ("x", "y", "radius"):
            if not _is_number(d.get(c)):
                return f'"{key}"[{k}] (disk {i}): {c} = {d.get(c)!r} is not a finite number'
        if d["radius"] <= 0:
            return f'"{key}"[{k}] (disk {i}): radius = {d["radius"]!r} is not positive'
    return None


def arch_record_problem(record: dict):
    """What keeps an arches.jsonl record from being drawn (snapshot, movie): it needs the time of
    the removal and, if it has one, a readable list of the arch's disks. None if nothing."""
    if not _is_number(record.get("time")):
        return f'"time" = {record.get("time")!r} is not a finite number of seconds'
    return disks_problem(record, "disks")


def read_arches(folder: str) -> list:
    """The found arches of arches.jsonl (records with "found": false are skipped; see read_jsonl
    for lines that are not JSON)."""
    path = os.path.join(folder, "arches.jsonl")
    if not os.path.isfile(path):
        return []
    records, _ = read_jsonl(path)
    return [a for a in records if a.get("found", bool(a.get("disks")))]


def read_summary(folder: str) -> dict:
    """summary.json of a run ({} without it); DataError naming it if it is not a JSON object."""
    from trajectory import read_json
    path = os.path.join(folder, "summary.json")
    if not folder or not os.path.isfile(path):
        return {}
    summary = read_json(path, DataError)
    if not isinstance(summary, dict):
        raise DataError(f"{path}: not a JSON object")
    return summary


# ----------------------------------------------------------------------------------- statistics

WHISKER_PERCENTILES = (0.065, 99.35)  # the paper's box-plot whiskers [%]


def survival(gaps):
    """The survival function P(dt >= tau) of `gaps`, exactly, at its jump points.

    Returns (tau, p): tau the distinct gap values in increasing order, p[k] = #{g >= tau[k]} / n.
    Between jumps, P(dt >= tau) for tau in (tau[k-1], tau[k]] equals p[k] (a left-continuous
    step function: plot with where="pre")."""
    import numpy as np
    g = np.sort(np.asarray(gaps, dtype=float))
    n = g.size
    if n == 0:
        return np.zeros(0), np.zeros(0)
    tau, first = np.unique(g, return_index=True)
    return tau, (n - first) / n


def box_stats(values) -> dict:
    """One box of the paper's Fig. 2, in the form matplotlib's Axes.bxp draws: the quartiles and
    median (q1, med, q3), the whiskers at the WHISKER_PERCENTILES quantiles themselves (whislo,
    whishi), and the values beyond them (fliers), quantiles as in quartiles(). (Axes.boxplot with
    whis=(0.065, 99.35) would end each whisker at the most extreme value inside those quantiles
    instead, a value of the data, and with ten values draw the whisker at the second largest.)"""
    import numpy as np
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        raise ValueError("box_stats: no finite values")
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    lo, hi = np.percentile(v, WHISKER_PERCENTILES)
    return {"q1": float(q1), "med": float(med), "q3": float(q3), "whislo": float(lo),
            "whishi": float(hi), "fliers": v[(v < lo) | (v > hi)]}


def quartiles(values):
    """(25 %, 50 %, 75 %) quantiles; NaNs if empty."""
    import numpy as np
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return (math.nan,) * 3
    return tuple(float(x) for x in np.percentile(v, [25, 50, 75]))


def median(values) -> float:
    return quartiles(values)[1]


def mean_sd(values):
    """(mean, sample standard deviation with ddof = 1; 0 for one value); NaNs if empty."""
    import numpy as np
    v = np.asarray([x for x in values if x is not None], dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return math.nan, math.nan
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0


BOOTSTRAP_RESAMPLES = 10000
BOOTSTRAP_SEED = 20120815


def bootstrap_median_ci(values, resamples: int = BOOTSTRAP_RESAMPLES, level: float = 0.95,
                        seed: int = BOOTSTRAP_SEED):
    """Percentile-bootstrap interval of the median: `resamples` resamples with replacement drawn
    by numpy's default generator seeded with `seed`; returns (low, high), NaNs if empty."""
    import numpy as np
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, v.size, size=(resamples, v.size))
    medians = np.median(v[idx], axis=1)
    alpha = (1.0 - level) / 2.0
    lo, hi = np.quantile(medians, [alpha, 1.0 - alpha])
    return float(lo), float(hi)


# -------------------------------------------------------------------------------------- helpers

def group(runs, *fields):
    """{(values of fields): [runs]} in sorted key order."""
    out = {}
    for run in runs:
        out.setdefault(tuple(getattr(run, f) for f in fields), []).append(run)
    return dict(sorted(out.items()))


def pure_runs(runs, engine: str):
    return [x for x in runs if x.engine == engine and x.pure]


def q_pure(runs, engine: str):
    """(Q_P, (Q_25, Q_50, Q_75), count) of the pure system of `engine`; Q_P NaN if absent."""
    pure = pure_runs(runs, engine)
    qs = quartiles([x.Q for x in pure])
    return qs[1], qs, len(pure)


def fmt(x, digits: int = 4) -> str:
    """A number for a Markdown table ('-' for NaN/None)."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.{digits}f}"


def fmt_g(x) -> str:
    """r and chi as they read best (0.4, 1, 0.05)."""
    return f"{x:g}"


def split_list(text: str, name: str) -> list[str]:
    """The trimmed entries of the comma list `text`, the value of option `name` (named in the
    errors): ValueError for an empty list or an empty entry ('0,,1', '0,1,'), as the C++
    split_list (core/settings.cpp) refuses them."""
    if not text.strip():
        raise ValueError(f"{name}: empty list")
    items = [s.strip() for s in text.split(",")]
    if "" in items:
        raise ValueError(f"{name}: '{text}' has an empty entry: give a comma list")
    return items


def parse_float_list(text: str, name: str) -> list[float]:
    """'0.2, 0.4,1' -> [0.2, 0.4, 1.0]; ValueError naming `name` otherwise (also for an empty
    entry: split_list)."""
    items = split_list(text, name)
    out = []
    for s in items:
        try:
            out.append(float(s))
        except ValueError:
            raise ValueError(f"{name}: '{s}' is not a number") from None
    return out


# So that the same data give the same figure files, byte for byte (a re-rendered figure is then
# not a spurious change): a fixed salt for the SVG's element ids (random by default), and savefig
# metadata without the date matplotlib otherwise writes into an SVG (a PNG has none).
REPRODUCIBLE_RC = {"svg.hashsalt": "clogsim"}
NO_DATE = {"svg": {"Date": None}, "png": None}


def setup_matplotlib():
    """matplotlib with the Agg backend and fonts readable at a paper's column width."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({
        "font.size": 10,
        "axes.labelsize": 11,
        "axes.titlesize": 11,
        "legend.fontsize": 9,
        "xtick.labelsize": 9,
        "ytick.labelsize": 9,
        "figure.dpi": 100,
        "savefig.dpi": 200,
        "savefig.bbox": "tight",
        "svg.fonttype": "none",
        **REPRODUCIBLE_RC,
        "axes.spines.top": True,
        "lines.linewidth": 1.4,
    })
    return plt


def panel_grid(n: int):
    """(fig, axes) for n panels of one figure, at most 3 to a row, fonts as setup_matplotlib;
    axes holds the n panels in order (the spare ones of the last row are hidden)."""
    plt = setup_matplotlib()
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def save_figure(fig, figures_dir: str, name: str) -> list[str]:
    """Saves fig as name.png and name.svg in figures_dir; returns the two paths. Both files
    depend only on the figure (no date in the SVG, ids from setup_matplotlib's fixed salt)."""
    os.makedirs(figures_dir, exist_ok=True)
    paths = []
    for ext in ("png", "svg"):
        p = os.path.join(figures_dir, f"{name}.{ext}")
        fig.savefig(p, metadata=NO_DATE[ext])
        paths.append(p)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return paths
