#!/usr/bin/env python3
"""Tests of `clogsim analyze` and `clogsim crosscheck` (tools/py) on synthetic sweep folders
with known numbers, written here: results.csv and run folders with egress.csv, arches.jsonl and
summary.json; and of `clogsim snapshot` and `clogsim movie` on bad input (DrawInputTest).

    python3 tests/py/test_analysis.py [unittest arguments, e.g. SurvivalTest]

With CLOGSIM_TEST_BINARY set to a clogsim binary, the commands are also run through it."""

import csv
import json
import math
import shutil
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
PY = os.path.normpath(os.path.join(HERE, "..", "..", "tools", "py"))
sys.path.insert(0, PY)
import clogsim_data as cd  # noqa: E402
import crosscheck  # noqa: E402

ANALYZE = os.path.join(PY, "analyze.py")
CROSSCHECK = os.path.join(PY, "crosscheck.py")
COLUMNS = list(cd.RESULT_COLUMNS)


def run_tool(script, *args, env=None):
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True,
                          env=e, timeout=300)


class ArchesJsonlTest(unittest.TestCase):
    """arches.jsonl as clogsim_data.read_arches reads it: records with "found": false are left out,
    so is an unfinished last line (no newline); any other line that is not JSON is refused."""

    def folder_with_arches(self, root, text):
        write_run(root, "edmd", 0.4, 0.0, 0, 1, 1, 0, 0)
        folder = os.path.join(root, "runs", "edmd_r0.4_chi0_0")
        with open(os.path.join(folder, "arches.jsonl"), "w") as f:
            f.write(text)
        return folder

    def test_found_records_are_read_and_a_cut_last_line_left_out(self):
        good = json.dumps(arch(1, 175.0)) + "\n"
        lost = json.dumps({"index": 1, "time": 12.0, "found": False, "disks": []}) + "\n"
        for tail in ("", good[:30]):
            with tempfile.TemporaryDirectory() as d:
                folder = self.folder_with_arches(d, good + lost + good + tail)
                got = cd.read_arches(folder)
                self.assertEqual([a["n_added"] for a in got], [1, 1], repr(tail))

    def test_a_malformed_complete_line_is_refused(self):
        import trajectory
        good = json.dumps(arch(1, 175.0)) + "\n"
        for text in (good[:30] + "\n" + good, good + good[:30] + "\n", good + "[1, 2]\n"):
            with tempfile.TemporaryDirectory() as d:
                folder = self.folder_with_arches(d, text)
                with self.assertRaises(cd.DataError) as e:
                    cd.read_arches(folder)
                self.assertIn(os.path.join(folder, "arches.jsonl") + ", line ", str(e.exception))
                with open(os.path.join(folder, "config.ini"), "w") as f:
                    f.write("[run]\nengine = edmd\n")
                with self.assertRaises(trajectory.TrajectoryError) as e:  # snapshot, movie
                    trajectory.load_run(folder, frames=False)
                self.assertIn(os.path.join(folder, "arches.jsonl") + ", line ", str(e.exception))


def write_run(root, engine, r, chi, i, q, q_tilde, arches, added_per_arch, exits=None,
              arch_records=None, duration=None):
    """One results row (returned) and its run folder (`duration` [s] in its summary.json if
    given)."""
    folder = os.path.join(root, "runs", f"{engine}_r{r:g}_chi{chi:g}_{i}")
    os.makedirs(folder, exist_ok=True)
    exits = exits if exits is not None else [(0.5 * k, "original") for k in range(1, 6)]
    with open(os.path.join(folder, "egress.csv"), "w") as f:
        f.write("t,id,species\n")
        for k, (t, s) in enumerate(exits):
            f.write(f"{t!r},{k},{s}\n")
    with open(os.path.join(folder, "arches.jsonl"), "w") as f:
        for a in arch_records or []:
            f.write(json.dumps(a) + "\n")
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump({"engine": engine, "r": r, "chi": chi, "Q": q, "Q_tilde": q_tilde,
                   "complete": True, **({"duration": duration} if duration else {})}, f)
    n_o = sum(s == "original" for _, s in exits)
    return {"engine": engine, "r": r, "chi": chi, "realization": i, "seed": 100 + i, "Q": q,
            "Q_tilde": q_tilde, "exits_original": n_o, "exits_added": len(exits) - n_o,
            "arches_removed": arches, "added_per_arch": added_per_arch, "wall_seconds": 1.5,
            "events": 0}


def write_results(root, rows):
    with open(os.path.join(root, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for row in rows:
            w.writerow(row)


def arch(n_added, max_angle):
    return {"index": 0, "time": 10.0, "found": True, "n_added": n_added,
            "disks": [], "branch_angles_deg": [170.0, max_angle, 170.0],
            "max_angle_deg": max_angle, "weak": max_angle > 180, "all": []}


def make_sweep(root, engine="box2d", shift=0.0):
    """Pure system: Q = 1.5, 1.6, 1.7 (Q_P = 1.6). r = 0.4, chi = 0.4: Q = 3.0 .. 4.5 (median
    3.75), Q_tilde = 2.0, 2.2, 2.6, 3.0 (median 2.4 = 1.5 Q_P), arches 2, 4, 4, 6 (mean 4, sd
    1.633), added per arch 0.5, 0.25, 0.5, 0 (pooled 4 / 16 = 0.25). r = 1, chi = 0.4: two runs."""
    rows = []
    for i, q in enumerate([1.5, 1.6, 1.7]):
        rows.append(write_run(root, engine, 1.0, 0.0, i, q + shift, q + shift, 3, 0.0,
                              arch_records=[arch(0, 175.0), arch(0, 185.0)]))
    for i, (q, qt, na, apa) in enumerate(zip([3.0, 3.5, 4.0, 4.5], [2.0, 2.2, 2.6, 3.0],
                                             [2, 4, 4, 6], [0.5, 0.25, 0.5, 0.0])):
        exits = [(0.3 * k, "original" if k % 3 else "added") for k in range(1, 20)]
        rows.append(write_run(root, engine, 0.4, 0.4, i, q + shift, qt + shift, na, apa,
                              exits=exits, arch_records=[arch(1, 200.0), arch(0, 160.0)]))
    for i in range(2):
        rows.append(write_run(root, engine, 1.0, 0.4, i, 1.6 + shift, 0.96 + shift, 3, 1.0))
    return rows


class SurvivalTest(unittest.TestCase):
    def test_survival_of_a_known_gap_list_is_exact(self):
        tau, p = cd.survival([3.0, 1.0, 0.5, 2.0, 1.0])
        self.assertEqual(list(tau), [0.5, 1.0, 2.0, 3.0])
        self.assertEqual(list(p), [1.0, 0.8, 0.4, 0.2])  # #{g >= tau} / 5
        tau, p = cd.survival([])
        self.assertEqual(tau.size, 0)

    def test_gaps_are_between_consecutive_original_exits(self):
        with tempfile.TemporaryDirectory() as d:
            exits = [(0.1, "original"), (0.3, "added"), (0.6, "original"), (0.6, "added"),
                     (1.6, "original"), (4.6, "original")]
            write_run(d, "box2d", 0.4, 0.4, 0, 1, 1, 0, 0, exits=exits)
            gaps = cd.original_gaps(os.path.join(d, "runs", "box2d_r0.4_chi0.4_0"))
            self.assertEqual([round(g, 12) for g in gaps], [0.5, 1.0, 3.0])

    def test_the_clog_rule_cuts_the_gaps(self):
        # A clog from 1.0 s cut at 6.0 s and again at 11.0 s (two arches removed), then an exit
        # at 11.25 s: gaps 5, 5, 0.25, not one of 10.25 s. The added exit at 11.5 s restarts the
        # clock but does not end a gap.
        with tempfile.TemporaryDirectory() as d:
            exits = [(0.5, "original"), (1.0, "original"), (11.25, "original"), (11.5, "added")]
            write_run(d, "box2d", 0.4, 0.4, 0, 1, 1, 1, 0, exits=exits)
            folder = os.path.join(d, "runs", "box2d_r0.4_chi0.4_0")
            self.assertEqual(list(cd.original_gaps(folder)), [0.5, 5.0, 5.0, 0.25])
            # Cut gaps read 5 s exactly (27.443 - 22.443 is 4.999999999999996 in doubles).
            exits = [(2.0, "original"), (22.443, "original"), (30.0, "original")]
            write_run(d, "box2d", 0.4, 0, 1, 1, 1, 1, 0, exits=exits)
            gaps = cd.original_gaps(os.path.join(d, "runs", "box2d_r0.4_chi0_1"))
            self.assertEqual(list(gaps), [5.0, 5.0, 5.0, 5.0, 0.443, 5.0, 2.557])
            _, p = cd.survival(gaps)
            self.assertEqual(p[-1], 5 / 7)  # P(dt >= 5 s)

    def test_a_firing_that_found_no_arch_does_not_cut(self):
        # The rule fires at 6.0 s and 11.0 s; at 6.0 s the finder found no arch (nothing was
        # removed, the clog went on): the gaps are 0.5, 10.0 and 0.25 s, and the clog from 1.0 s
        # to 11.0 s is one stretch, ended by the removal at 11.0 s. (Cut at every firing, the
        # frozen piles of edmd.sleep_speed x 10 read as clogs of 5 s, one every 5 s.)
        with tempfile.TemporaryDirectory() as d:
            exits = [(0.5, "original"), (1.0, "original"), (11.25, "original")]
            records = [{"index": 0, "time": 6.0, "found": False, "disks": []},
                       {"index": 1, "time": 11.0, "found": True, "disks": []}]
            write_run(d, "edmd", 0.4, 0, 0, 1, 1, 1, 0, exits=exits, arch_records=records)
            folder = os.path.join(d, "runs", "edmd_r0.4_chi0_0")
            with open(os.path.join(folder, "summary.json"), "w") as f:
                json.dump({"duration": 12.0, "complete": True}, f)
            self.assertEqual(list(cd.clog_rule_times(folder)), [6.0, 11.0])
            self.assertEqual(list(cd.removal_times(folder)), [11.0])
            self.assertEqual(list(cd.original_gaps(folder)), [0.5, 10.0, 0.25])
            self.assertEqual(cd.clog_intervals(folder),
                             [(0.5, "exit"), (0.5, "exit"), (10.0, "rule"), (0.25, "exit"),
                              (0.75, "end")])
            self.assertEqual(cd.long_clogs(folder), (1, 0))
            # a miss at an instant the rule never fired at: the files do not belong together
            records[0]["time"] = 7.0
            write_run(d, "edmd", 0.4, 0, 0, 1, 1, 1, 0, exits=exits, arch_records=records)
            with self.assertRaises(cd.DataError):
                cd.removal_times(folder)
            # misses counted by summary.json, arches.jsonl gone: which firings is unknown
            os.remove(os.path.join(folder, "arches.jsonl"))
            self.assertEqual(list(cd.removal_times(folder)), [6.0, 11.0])
            with open(os.path.join(folder, "summary.json"), "w") as f:
                json.dump({"duration": 12.0, "complete": True, "arches_not_found": 1}, f)
            with self.assertRaises(cd.DataError):
                cd.removal_times(folder)

    def test_the_clog_rule_instants_are_those_of_arches_jsonl(self):
        # Found from egress.csv and experiment.clog_time: the clock restarts at every exit,
        # either species, and at every firing; an exit at the instant it reads 5 s stops it, and
        # so does the end of the run. Checked against the records of committed runs of both
        # engines, pure and mixed.
        with tempfile.TemporaryDirectory() as d:
            exits = [(6.0, "added"), (10.0, "original"), (20.5, "original")]
            write_run(d, "box2d", 0.4, 0.4, 0, 1, 1, 1, 0, exits=exits)
            folder = os.path.join(d, "runs", "box2d_r0.4_chi0.4_0")
            with open(os.path.join(folder, "summary.json"), "w") as f:
                json.dump({"duration": 30.5, "complete": True}, f)
            self.assertEqual(list(cd.clog_rule_times(folder)), [5.0, 15.0, 20.0, 25.5])
        here = os.path.dirname(os.path.abspath(__file__))
        paper = os.path.join(here, "..", "..", "validation", "paper")
        checked = 0
        for sub in ("crosscheck-headline/runs", "edmd-sweep/mixed/runs", "edmd-sweep/pure/runs"):
            root = os.path.join(paper, sub)
            for name in sorted(os.listdir(root)) if os.path.isdir(root) else []:
                folder = os.path.join(root, name)
                path = os.path.join(folder, "arches.jsonl")
                if not os.path.isfile(path):
                    continue
                with open(path) as f:
                    recorded = [json.loads(line)["time"] for line in f if line.strip()]
                got = cd.clog_rule_times(folder)
                self.assertEqual(len(got), len(recorded), folder)
                for a, b in zip(got, recorded):
                    self.assertAlmostEqual(a, b, delta=1e-9, msg=folder)
                checked += 1
        self.assertGreaterEqual(checked, 30)  # 20 Box2D, 6 mixed and 7 pure EDMD runs

    def test_long_clogs_and_the_flowing_rate(self):
        # Clog clock (clog_time 5 s, duration 20 s): exits at 0.5, 0.7, 0.9, 1.0 (added), 3.0,
        # 9.2 and 9.45; the rule fires at 8.0, 14.45 and 19.45. Clogs of 1 s or more: 1.0-3.0 and
        # 8.0-9.2 ended by an exit (broken), 3.0-8.0, 9.45-14.45 and 14.45-19.45 by the rule. The
        # flowing rate counts original exits less than 1 s apart: 3 intervals in 0.65 s.
        with tempfile.TemporaryDirectory() as d:
            exits = [(0.5, "original"), (0.7, "original"), (0.9, "original"), (1.0, "added"),
                     (3.0, "original"), (9.2, "original"), (9.45, "original")]
            write_run(d, "edmd", 0.4, 0.4, 0, 1, 1, 3, 0, exits=exits)
            folder = os.path.join(d, "runs", "edmd_r0.4_chi0.4_0")
            with open(os.path.join(folder, "summary.json"), "w") as f:
                json.dump({"duration": 20.0, "complete": True}, f)
            self.assertEqual(cd.long_clogs(folder), (5, 2))
            self.assertEqual(cd.long_clogs(folder, at_least=2.5), (3, 0))
            long = [(n, k) for n, k in cd.clog_intervals(folder) if n >= 1.0]
            self.assertEqual(long, [(2.0, "exit"), (5.0, "rule"), (1.2, "exit"), (5.0, "rule"),
                                    (5.0, "rule")])
            self.assertEqual(len(cd.clog_intervals(folder)), 11)  # 7 exits, 3 firings, the end
            self.assertEqual(cd.clog_intervals(folder)[-1], (0.55, "end"))  # 19.45-20, censored
            self.assertAlmostEqual(cd.flowing_rate(folder), 3 / 0.65, places=12)
            write_run(d, "edmd", 0.4, 0.4, 0, 1, 1, 0, 0, exits=[(2.0, "original")])
            self.assertTrue(math.isnan(cd.flowing_rate(folder)))
            # 2.3 - 1.3 is 0.9999999999999998 in doubles: a 1 s clog, as the gaps have it
            write_run(d, "edmd", 0.4, 0.4, 0, 1, 1, 0, 0,
                      exits=[(0.9, "original"), (1.3, "original"), (2.3, "original")])
            self.assertEqual(cd.long_clogs(folder), (1, 1))  # 1.3-2.3 (the run ends at 2.3)
            self.assertAlmostEqual(cd.flowing_rate(folder), 1 / 0.4, places=9)

    def test_removal_outcomes(self):
        # Removals at 5 s (nothing left before the next: failed), 10 s (the originals at 10.5
        # and 11 s and an added disk at 12 s: released, 3 exits) and 17 s (the last; an
        # original at 21 s: released, 1 exit). By the originals alone: 2 and 1 exits; by the
        # added disks: 5 s failed, 10 s released 1, 17 s neither.
        with tempfile.TemporaryDirectory() as d:
            exits = [(10.5, "original"), (11.0, "original"), (12.0, "added"), (21.0, "original")]
            write_run(d, "box2d", 0.4, 0.4, 0, 1, 1, 4, 0, exits=exits, duration=22.0)
            folder = os.path.join(d, "runs", "box2d_r0.4_chi0.4_0")
            self.assertEqual(list(cd.removal_times(folder)), [5.0, 10.0, 17.0])
            self.assertEqual(cd.removal_outcomes(folder), (2, 1, 2.0))  # 3 after 10 s, 1 after 17
            self.assertEqual(cd.removal_outcomes(folder, "original"), (2, 1, 1.5))
            self.assertEqual(cd.removal_outcomes(folder, "added"), (1, 1, 1.0))
            # a last removal with nothing after it is neither released nor failed
            write_run(d, "box2d", 0.4, 0.4, 0, 1, 1, 1, 0, exits=[(1.0, "original")],
                      duration=8.0)
            self.assertEqual(list(cd.removal_times(folder)), [6.0])
            released, failed, per = cd.removal_outcomes(folder)
            self.assertEqual((released, failed), (0, 0))
            self.assertTrue(math.isnan(per))

    def test_a_run_whose_egress_stops_short_has_no_gaps(self):
        # pure-tc1e-8 realization 1 of the old edmd-sweep: egress.csv ends at 99 s, its summary
        # counts 688 exits to 150 s; cut gaps from it would fire the clog rule every 5 s to 150 s.
        with tempfile.TemporaryDirectory() as d:
            row = write_run(d, "edmd", 0.4, 0, 0, 1, 1, 0, 0)
            row["exits_original"] = 9  # egress.csv holds 5
            write_results(d, [row])
            (run,) = cd.load_sweep(d)
            self.assertEqual(run.lacking(), ["egress.csv (5 of 9 exits)"])
            self.assertEqual(run.gaps().size, 0)
            self.assertIn("egress.csv (5 of 9 exits)", " ".join(cd.lacking_note([run])))

    def test_bootstrap_interval_is_reproducible_and_brackets_the_median(self):
        v = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
        a = cd.bootstrap_median_ci(v)
        self.assertEqual(a, cd.bootstrap_median_ci(v))
        self.assertLessEqual(a[0], 4.0)
        self.assertGreaterEqual(a[1], 4.0)
        self.assertTrue(all(math.isnan(x) for x in cd.bootstrap_median_ci([])))


class BoxStatsTest(unittest.TestCase):
    def test_whiskers_are_at_the_paper_quantiles_with_the_extremes_beyond(self):
        import numpy as np
        values = [float(k) for k in range(1, 11)]  # 1 .. 10
        b = cd.box_stats(values + [math.nan])  # (a NaN is left out)
        # linear quantiles: 0.065 % at 1 + 0.00065 * 9, 99.35 % at 1 + 0.9935 * 9
        self.assertAlmostEqual(b["whislo"], 1.00585, places=12)
        self.assertAlmostEqual(b["whishi"], 9.9415, places=12)
        self.assertEqual((b["q1"], b["med"], b["q3"]), (3.25, 5.5, 7.75))
        self.assertEqual(list(b["fliers"]), [1.0, 10.0])  # beyond the whiskers: the diamonds
        # matplotlib's own whis=(0.065, 99.35) puts the upper whisker on a value of the data (9)
        from matplotlib import cbook
        self.assertEqual(cbook.boxplot_stats(np.array(values), whis=cd.WHISKER_PERCENTILES)[0]
                         ["whishi"], 9.0)
        with self.assertRaises(ValueError):
            cd.box_stats([math.nan])


class EgressTest(unittest.TestCase):
    """egress.csv as clogsim_data.read_egress and trajectory.load_run read it: the unfinished last
    line of an interrupted run (no newline) is left out, any other malformed row is refused."""

    def folder_with_egress(self, root, text):
        write_run(root, "box2d", 0.4, 0.4, 0, 1, 1, 0, 0)
        folder = os.path.join(root, "runs", "box2d_r0.4_chi0.4_0")
        with open(os.path.join(folder, "config.ini"), "w") as f:
            f.write("[run]\nengine = box2d\n")
        with open(os.path.join(folder, "egress.csv"), "w", newline="") as f:
            f.write(text)
        return folder

    def test_an_unfinished_last_line_is_left_out(self):
        import trajectory
        # Cut before the species (csv reads it as None, which raised AttributeError), inside the
        # time ("12.34" of "12.3456") and inside the species (read as an exit of species "orig").
        for cut in ("1.2", "12.34", "1.5,3,orig"):
            with tempfile.TemporaryDirectory() as d:
                folder = self.folder_with_egress(
                    d, "t,id,species\n0.5,1,original\n1.0,2,added\n" + cut)
                t, s = cd.read_egress(folder)
                self.assertEqual(list(t), [0.5, 1.0], cut)
                self.assertEqual(list(s), ["original", "added"], cut)
                self.assertEqual(trajectory.load_run(folder, frames=False).exits,
                                 [(0.5, 1, "original"), (1.0, 2, "added")], cut)

    def test_a_malformed_complete_line_is_refused(self):
        import trajectory
        # A complete line (it ends with a newline) is no unfinished write: a short row, a
        # species that is neither, an id that is no integer, a time that is none are errors
        # naming the file and line, within the file or as its last line.
        for bad in ("1.2", "1.5,3,orig", "1.5,3.5,original", "x,3,original"):
            for after in ("1.8,4,added\n", ""):
                with tempfile.TemporaryDirectory() as d:
                    folder = self.folder_with_egress(
                        d, "t,id,species\n0.5,1,original\n" + bad + "\n" + after)
                    where = os.path.join(folder, "egress.csv") + ", line 3"
                    with self.assertRaises(cd.DataError) as e:
                        cd.read_egress(folder)
                    self.assertIn(where, str(e.exception))
                    with self.assertRaises(trajectory.TrajectoryError) as e:
                        trajectory.load_run(folder, frames=False)
                    self.assertIn(where, str(e.exception))


class IniTest(unittest.TestCase):
    """trajectory.read_ini reads comments as clogsim does (core/settings.cpp)."""

    def test_comments_start_only_at_a_blank_or_the_line_start(self):
        import trajectory
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "config.ini")
            with open(path, "w", encoding="utf-8") as f:
                f.write("# a comment\n; another\n[sweep]\nout = runs/a#2\n"
                        "x = 3  # m\ny = 4\t; s\nz = a;b\n[edmd]\ntc = 1e-7\n")
            self.assertEqual(trajectory.read_ini(path),
                             {"sweep.out": "runs/a#2", "sweep.x": "3", "sweep.y": "4",
                              "sweep.z": "a;b", "edmd.tc": "1e-7"})

    def test_a_line_that_is_no_setting_is_refused_naming_the_file_and_line(self):
        # (read as the defaults, a damaged config.ini changed clog-statics' answers silently)
        import trajectory
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "config.ini")
            for text, line in (("garbage\n", 1), ("[run]\nengine = box2d\n= 3\n", 3),
                               ("[run]\n[silo\n", 2)):
                with open(path, "w", encoding="utf-8") as f:
                    f.write(text)
                with self.assertRaises(trajectory.TrajectoryError) as e:
                    trajectory.read_ini(path)
                self.assertIn(f"{path}:{line}: expected 'name = value'", str(e.exception))
                with self.assertRaises(cd.DataError) as e:  # analyze, crosscheck
                    cd.clog_time_of(tmp)
                self.assertIn(f"{path}:{line}:", str(e.exception))


SNAPSHOT = os.path.join(PY, "snapshot.py")
MOVIE = os.path.join(PY, "movie.py")
XYZ_HEADER = ('Lattice="1 0 0 0 6.36 0 0 0 0.13" Origin="-0.5 0 -0.065" pbc="F F F" '
              "Properties=species:S:1:pos:R:3:id:I:1:radius:R:1:angle:R:1:velo:R:2:omega:R:1")


def write_drawn_run(folder):
    """A tiny Box2D run folder as `clogsim run --frames 0.5` writes it: 3 disks, frames at 0,
    0.5 and 1 s, one exit, and one arch (disks 0 and 1) removed at t = 1 s."""
    os.makedirs(folder, exist_ok=True)
    disks = [{"id": 0, "x": -0.1, "y": 0.1, "radius": 0.065, "species": "original"},
             {"id": 1, "x": 0.1, "y": 0.1, "radius": 0.065, "species": "original"},
             {"id": 2, "x": 0.0, "y": 1.0, "radius": 0.065, "species": "original"}]
    with open(os.path.join(folder, "config.ini"), "w") as f:
        f.write("[run]\nengine = box2d\nframes = 0.5\n[experiment]\nn_disks = 3\n"
                "mixing_ratio = 0\nclog_time = 5\n")
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump({"engine": "box2d", "r": 1.0, "chi": 0.0, "complete": True}, f)
    with open(os.path.join(folder, "egress.csv"), "w") as f:
        f.write("t,id,species\n0.7,2,original\n")
    with open(os.path.join(folder, "arches.jsonl"), "w") as f:
        f.write(json.dumps({"index": 0, "time": 1.0, "found": True, "n_added": 0,
                            "disks": disks[:2], "all": disks}) + "\n")
    with open(os.path.join(folder, "trajectory.xyz"), "w") as f:
        for t in (0, 0.5, 1):
            f.write(f"3\n{XYZ_HEADER} Time={t}\n")
            for d in disks:
                f.write(f"original {d['x']} {d['y']} 0 {d['id']} {d['radius']} 0 0 0 0\n")
    return folder


ENERGY_DRIFT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "validation",
                            "paper", "energy_drift.py")


class EnergyDriftTest(unittest.TestCase):
    """validation/paper/energy_drift.py on a staged run: one disk in free fall (its mechanical
    energy is constant) and one at rest, frames every 0.025 s to 0.3 s, kicks at 0.1, 0.2 and
    0.3 s, an exit at 0.06 s."""

    def write(self, folder, pumps):
        """`pumps`: {frame index: vx of the resting disk from that frame on}."""
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, "config.ini"), "w") as f:
            f.write("[run]\nengine = edmd\nframes = 0.025\n[experiment]\nn_disks = 2\n")
        with open(os.path.join(folder, "egress.csv"), "w") as f:
            f.write("t,id,species\n0.06,1,original\n")
        open(os.path.join(folder, "arches.jsonl"), "w").close()
        vx = 0.0
        with open(os.path.join(folder, "trajectory.xyz"), "w") as f:
            for k in range(13):
                t = 0.025 * k
                vx = pumps.get(k, vx)
                f.write(f"2\n{XYZ_HEADER} Time={t!r}\n")
                f.write(f"original 0.2 {3.0 - 4.9 * t * t!r} 0 0 0.065 0 0 {-9.8 * t!r} 0\n")
                f.write(f"original -0.2 1.0 0 1 0.065 0 {vx!r} 0 0\n")
        return folder

    def test_a_rise_between_actions_is_found_and_one_beside_an_action_is_not(self):
        with tempfile.TemporaryDirectory() as d:
            # 12 stretches; those touching a kick (0.1, 0.2, 0.3 s) or the exit are left out: 6
            quiet = self.write(os.path.join(d, "quiet"), {3: 0.0})
            res = run_tool(ENERGY_DRIFT, quiet)
            self.assertEqual(res.returncode, 0, res.stderr + res.stdout)
            self.assertIn(f"| {quiet} | edmd | 6 | 0 | 0 | 0 |", res.stdout)
            # a speed of 0.01 m/s from nowhere in (0.05, 0.075] s, beside the exit: not counted
            beside = self.write(os.path.join(d, "beside"), {3: 0.01})
            res = run_tool(ENERGY_DRIFT, beside)
            self.assertEqual(res.returncode, 0, res.stderr + res.stdout)
            self.assertIn("| 6 | 0 | 0 | 0 |", res.stdout)
            # the same in (0.125, 0.15] s, where nothing acts: found, and far above 1 % of the
            # kicks' mean input (3 kicks x 2 disks x (2 x (5e-5)^2 / 3) / (2 m))
            pumped = self.write(os.path.join(d, "pumped"), {6: 0.01})
            res = run_tool(ENERGY_DRIFT, pumped)
            self.assertEqual(res.returncode, 1, res.stderr + res.stdout)
            m = math.pi * 0.065 ** 2
            rise, driving = 0.5 * m * 0.01 ** 2, 3 * 2 * (2 * 5e-5 ** 2 / 3) / (2 * m)
            self.assertIn(f"| 6 | 1 | {rise:.3g} | {rise:.3g} | {driving:.3g} | "
                          f"{rise / driving:.3g} | FAILS (<= 0.01) |", res.stdout)
            self.assertEqual(run_tool(ENERGY_DRIFT, "--share", "2", pumped).returncode, 0)
            # a run without frames: refused
            os.remove(os.path.join(quiet, "trajectory.xyz"))
            res = run_tool(ENERGY_DRIFT, quiet)
            self.assertEqual(res.returncode, 2, res.stdout)
            self.assertIn("no trajectory.xyz", res.stderr)


class EnergyDriftOfRealRunsTest(unittest.TestCase):
    """energy_drift.py on real runs of both engines (60 disks at r = 0.4, chi = 0.4, 0.5 s of
    settling, 1 s of flow, frames every 5 ms; 2 s of wall time in Release): the event-driven
    packing gains no energy between the protocol's actions beyond a lift's budget, and Box2D's
    does (measured: in 155 quiet stretches, no rise against about half of them), which shows the
    check sees a gain where there is one."""

    def test_edmd_passes_and_box2d_fails(self):
        binary = os.environ["CLOGSIM_TEST_BINARY"]
        with tempfile.TemporaryDirectory() as d:
            for engine in ("edmd", "box2d"):
                res = subprocess.run(
                    [binary, "run", "--engine", engine, "--chi", "0.4", "--duration", "1",
                     "--seed", "4", "--frames", "0.005", "--set", "experiment.settle_time=0.5",
                     "--set", "experiment.n_disks=60", "--out", os.path.join(d, engine), "-q"],
                    capture_output=True, text=True, timeout=1200)
                self.assertEqual(res.returncode, 0, res.stderr)
            res = run_tool(ENERGY_DRIFT, os.path.join(d, "edmd"))
            self.assertEqual(res.returncode, 0, res.stdout + res.stderr)
            row = [line for line in res.stdout.splitlines() if "| edmd |" in line][0]
            cells = [c.strip() for c in row.strip("|").split("|")]
            self.assertGreater(int(cells[2]), 100)  # quiet stretches checked
            # no rise beyond one lift's budget for an original disk, m (2 lift_speed)^2 / 2
            self.assertLessEqual(float(cells[4]), 0.5 * math.pi * 0.065 ** 2 * (2e-3) ** 2, row)
            res = run_tool(ENERGY_DRIFT, os.path.join(d, "box2d"))
            self.assertEqual(res.returncode, 1, res.stdout + res.stderr)
            self.assertIn("FAILS", res.stdout)


class DrawInputTest(unittest.TestCase):
    """`clogsim snapshot` and `clogsim movie` (tools/py) on bad options and damaged run folders:
    a one-line message and exit status 2, never a traceback, and nothing drawn (the PNG of a
    NaN time was the frame at t = 0)."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run = write_drawn_run(os.path.join(self.tmp.name, "run"))
        self.png = os.path.join(self.tmp.name, "out.png")

    def tearDown(self):
        self.tmp.cleanup()

    def refused(self, script, *args, says):
        res = run_tool(script, *args)
        what = f"{os.path.basename(script)} {' '.join(args)}"
        self.assertEqual(res.returncode, 2, what + ": " + res.stderr)
        self.assertNotIn("Traceback", res.stderr, what)
        self.assertIn(says, res.stderr, what)
        self.assertFalse(os.path.exists(self.png), what)

    def damage(self, name, data):
        with open(os.path.join(self.run, name), "wb") as f:
            f.write(data)

    def test_the_run_folder_draws(self):
        for script, args in ((SNAPSHOT, ["--time", "0.5"]), (SNAPSHOT, ["--arch", "1"]),
                             (MOVIE, ["--from", "0.5"])):
            res = run_tool(script, self.run, *args, "--out", self.png)
            self.assertEqual(res.returncode, 0, res.stderr)
            self.assertGreater(os.path.getsize(self.png), 1000)
            os.remove(self.png)

    def test_a_time_that_is_not_a_time_is_refused(self):
        for t in ("nan", "-1"):
            self.refused(SNAPSHOT, self.run, "--time", t, "--out", self.png,
                         says=f"--time {t}: a time in seconds")

    def test_a_ylim_that_cannot_be_drawn_is_refused(self):
        for script, extra in ((SNAPSHOT, ["--time", "0.5"]), (MOVIE, ["--from", "0.5"])):
            for y0, y1, says in (("1", "0", "the first end must be below the second"),
                                 ("0", "0", "the first end must be below the second"),
                                 ("nan", "1", "both ends must be finite"),
                                 ("100", "200", "shows none of the silo")):
                self.refused(script, self.run, *extra, "--ylim", y0, y1, "--out", self.png,
                             says=f"--ylim {y0} {y1}: " + says)
        # too tall a still (480x444535 pixels), too wide a movie frame (the range too short)
        self.refused(SNAPSHOT, self.run, "--time", "0.5", "--ylim", "0", "1000", "--out",
                     self.png, says="more than 16384 a side")
        self.refused(MOVIE, self.run, "--from", "0.5", "--ylim", "0", "0.001", "--out",
                     self.png, says="more than 16384 a side")

    def test_movie_options_out_of_range_are_refused_before_any_frame(self):
        mp4 = os.path.join(self.tmp.name, "out.mp4")
        for option, value, says in (("--fps", "nan", "--fps nan"), ("--fps", "inf", "--fps inf"),
                                    ("--fps", "1e-9", "--fps 1e-09"), ("--crf", "100", "0 to 51"),
                                    ("--crf", "-1", "0 to 51"), ("--height", "100000", "16384")):
            self.refused(MOVIE, self.run, option, value, "--out", mp4, says=says)
            self.assertFalse(os.path.exists(mp4))

    def test_a_movie_without_a_known_extension_is_refused_before_any_frame(self):
        # (ffmpeg found no container for "m" or "" and failed, status 1, once the frames were
        # being rendered)
        for out in (os.path.join(self.tmp.name, "m"), "", os.path.join(self.tmp.name, "m.webm")):
            self.refused(MOVIE, self.run, "--out", out,
                         says=f"--out {out or repr('')}: give a file name ending in .mp4, .m4v, "
                              ".mov, .mkv (a movie) or .png (one frame)")
            self.assertFalse(out and os.path.exists(out), out)

    def test_damaged_files_of_the_run_are_refused_naming_them(self):
        import trajectory
        good = {}
        for name in ("summary.json", "trajectory.xyz", "config.ini", "arches.jsonl"):
            with open(os.path.join(self.run, name), "rb") as f:
                good[name] = f.read()
        elf = b"\x7fELF\x02\x01\x01\x00" + bytes(range(256))
        arch = json.loads(good["arches.jsonl"])
        cases = [("summary.json", good["summary.json"][:20], "summary.json: not JSON"),
                 ("trajectory.xyz", elf, "trajectory.xyz: not a text file"),
                 ("config.ini", elf, "config.ini: not a text file"),
                 ("config.ini", b"garbage\n", "config.ini:1: expected 'name = value'")]
        for key, value in (("time", None), ("disks", [dict(arch["disks"][0], id=3.7)])):
            rec = {k: v for k, v in arch.items() if k != key or value is not None}
            if value is not None:
                rec[key] = value
            cases.append(("arches.jsonl", (json.dumps(rec) + "\n").encode(),
                          "arches.jsonl, line 1: "))
        for name, data, says in cases:
            self.damage(name, data)
            for script, extra in ((SNAPSHOT, ["--time", "0.5"]), (SNAPSHOT, ["--arch", "1"]),
                                  (MOVIE, ["--from", "0.5"])):
                self.refused(script, self.run, *extra, "--out", self.png,
                             says=os.path.join(self.run, says))
            with self.assertRaises(trajectory.TrajectoryError):
                trajectory.load_run(self.run)
            self.damage(name, good[name])

    def test_a_run_without_egress_shows_its_exits_as_unknown(self):
        # (it showed "exits: 0 original, 0 added" and "Q~ = 0.00 /s", the look of a clog)
        import draw
        import movie
        import trajectory
        os.remove(os.path.join(self.run, "egress.csv"))
        run = trajectory.load_run(self.run)
        self.assertFalse(run.exits_known)
        fig = draw.new_figure(400, 600)
        panel = movie.Panel(fig, run, (0, 0, 300, 400), (400, 600), 118,
                            draw.default_ylim(draw.Silo.from_config(run.config)))
        panel.update(run.frames[-1])
        self.assertEqual(panel.counts.get_text(), "exits: unknown (no egress.csv)")
        self.assertTrue(panel.rate.get_text().startswith("Q~ = ?"), panel.rate.get_text())
        res = run_tool(MOVIE, self.run, "--from", "1", "--out", self.png)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("has no egress.csv: its exits and Q~ are shown as unknown", res.stderr)
        self.assertTrue(trajectory.load_run(write_drawn_run(self.run)).exits_known)


class AnalyzeTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        write_results(self.dir, make_sweep(self.dir))

    def tearDown(self):
        self.tmp.cleanup()

    def test_report_has_the_expected_numbers_and_every_figure(self):
        res = run_tool(ANALYZE, self.dir)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.dir, "report.md")) as f:
            report = f.read()
        self.assertIn("**Q_P = 1.6000 /s**", report)
        self.assertIn("quartiles 1.5500, 1.6500", report)
        # r, chi, runs, median Q, Q 25 %, Q 75 %, Q/Q_P, median Q_tilde, ...
        self.assertIn("| 0.4 | 0.4 | 4 | 3.7500 | 3.3750 | 4.1250 | 2.344 | 2.4000 | 2.1500 | "
                      "2.7000 | 1.500 | 4.00 ± 1.63 | 0.250 |", report)
        self.assertIn("| 1 | 0.4 | 2 | 1.6000 |", report)
        # Angles: pure 175, 185 (x3 runs); mixed with added 200 (x4); without 160 (x4).
        self.assertIn("| pure system | 6 | 6 | 180.0 | 3 (50 %) |", report)
        self.assertIn("| mixed, with added disks | 4 | 4 | 200.0 | 4 (100 %) |", report)
        self.assertIn("| mixed, without added disks | 4 | 4 | 160.0 | 0 (0 %) |", report)
        for name in ("flow", "survival", "arches", "angles"):
            for ext in ("png", "svg"):
                path = os.path.join(self.dir, "figures", f"box2d_{name}.{ext}")
                self.assertTrue(os.path.isfile(path), path)
                self.assertGreater(os.path.getsize(path), 1000, path)
                self.assertIn(f"figures/box2d_{name}.{ext}", report)

    def test_the_same_sweep_gives_the_same_figure_files(self):
        # No date and no random ids in the SVGs: re-running analyze on unchanged data must not
        # change a committed figure (it did, every time, before the fixed hash salt).
        def figures():
            d = os.path.join(self.dir, "figures")
            out = {}
            for name in sorted(os.listdir(d)):
                with open(os.path.join(d, name), "rb") as f:
                    out[name] = f.read()
            return out
        self.assertEqual(run_tool(ANALYZE, self.dir).returncode, 0)
        first = figures()
        self.assertEqual(run_tool(ANALYZE, self.dir).returncode, 0)
        second = figures()
        self.assertEqual(sorted(first), sorted(second))
        self.assertTrue(any(n.endswith(".svg") for n in first), sorted(first))
        for name in first:
            self.assertEqual(first[name], second[name], name)
        self.assertNotIn(b"<dc:date>", first["box2d_flow.svg"])

    def test_integrity_of_the_runs_is_tabulated(self):
        runs = sorted(d for d in os.listdir(os.path.join(self.dir, "runs"))
                      if d.startswith("box2d_r0.4_chi0.4_"))
        self.assertEqual(len(runs), 4)
        for k, name in enumerate(runs):
            path = os.path.join(self.dir, "runs", name, "summary.json")
            with open(path) as f:
                summary = json.load(f)
            summary["integrity"] = {"escapes": 1, "max_overlap": 0.1 * (k + 1), "max_outside": k}
            with open(path, "w") as f:
                json.dump(summary, f)
        res = run_tool(ANALYZE, self.dir)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.dir, "report.md")) as f:
            report = f.read()
        # r, chi, runs checked, escapes, deepest overlap (max, median), most outside
        self.assertIn("| 0.4 | 0.4 | 4 | 4 | 0.400, 0.250 | 3 |", report)
        self.assertIn("| 1 | 0.4 | 0 | - | - | - |", report)  # no integrity recorded

    def test_a_malformed_arches_file_is_refused_with_its_name_by_analyze_and_crosscheck(self):
        # (both engines, so that crosscheck compares, and reads, the arches)
        write_results(self.dir, make_sweep(self.dir) + make_sweep(self.dir, "edmd"))
        path = os.path.join(self.dir, "runs", "box2d_r0.4_chi0.4_2", "arches.jsonl")
        with open(path, "a") as f:
            f.write("{not json\n")
        for tool, args in ((ANALYZE, [self.dir]), (CROSSCHECK, ["--report-only", "--out", self.dir])):
            res = run_tool(tool, *args)
            self.assertEqual(res.returncode, 2, res.stderr)
            self.assertIn(path + ", line 3: not a JSON record", res.stderr)
            self.assertNotIn("Traceback", res.stderr)

    def test_missing_run_folders_and_files_are_reported_not_fatal(self):
        import shutil
        shutil.rmtree(os.path.join(self.dir, "runs", "box2d_r1_chi0.4_1"))
        res = run_tool(ANALYZE, self.dir)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.dir, "report.md")) as f:
            self.assertIn("**1 run(s) lack data** under runs/ (left out: the gaps of a run "
                          "without egress.csv or with fewer exits in it than counted, the arches "
                          "of one without arches.jsonl; flow rates come from results.csv): "
                          "box2d r=1 chi=0.4 #1: run folder", f.read())
        # A folder without its arches (or its exits) used to count as one without any.
        os.remove(os.path.join(self.dir, "runs", "box2d_r0.4_chi0.4_2", "arches.jsonl"))
        os.remove(os.path.join(self.dir, "runs", "box2d_r1_chi0_0", "egress.csv"))
        for tool, report in ((ANALYZE, "report.md"), (CROSSCHECK, crosscheck.REPORT_NAME)):
            args = [self.dir] if tool == ANALYZE else ["--report-only", "--out", self.dir]
            res = run_tool(tool, *args)
            self.assertEqual(res.returncode, 0, res.stderr)
            with open(os.path.join(self.dir, report)) as f:
                text = f.read()
            self.assertIn("**3 run(s) lack data**", text)
            self.assertIn("box2d r=0.4 chi=0.4 #2: arches.jsonl", text)
            self.assertIn("box2d r=1 chi=0 #0: egress.csv", text)

    def test_a_sweep_without_pure_runs_or_only_pure_runs_is_analysed(self):
        for keep in (lambda row: row["chi"] > 0, lambda row: row["chi"] == 0):
            with tempfile.TemporaryDirectory() as d:
                write_results(d, [row for row in make_sweep(d) if keep(row)])
                res = run_tool(ANALYZE, d)
                self.assertEqual(res.returncode, 0, res.stderr)
                with open(os.path.join(d, "report.md")) as f:
                    report = f.read()
                if keep({"chi": 0.4}):
                    self.assertIn("Q_P is unknown", report)
                else:
                    self.assertIn("**Q_P = 1.6000 /s**", report)
                self.assertEqual(len(os.listdir(os.path.join(d, "figures"))), 8)

    def test_pure_runs_that_never_flowed_are_named_as_such(self):
        # (the report said "No pure-system runs" above a table that listed them)
        rows = [dict(row, Q=0.0, Q_tilde=0.0) if row["chi"] == 0 else row
                for row in make_sweep(self.dir)]
        write_results(self.dir, rows)
        res = run_tool(ANALYZE, self.dir)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.dir, "report.md")) as f:
            report = f.read()
        self.assertIn("Q_P = 0 /s, the median Q of the 3 pure-system runs (chi = 0); ratios are "
                      "not given.", report)
        self.assertNotIn("No pure-system runs", report)

    def test_a_damaged_results_csv_or_summary_is_refused_naming_it(self):
        path = os.path.join(self.dir, "results.csv")
        with open(path, "rb") as f:
            whole = f.read()
        second = whole.index(b"\n", whole.index(b"\n") + 1) + 1  # the start of line 3
        for data, says in ((b"\x7fELF\x02\x01\x01\x00" + bytes(range(256)),
                            f"{path}: not a text file"),
                           (whole[:second + 20], f"{path}, line 3: no end of line"),
                           (whole[:-3], f"{path}, line 10: no end of line"),  # in its last field
                           (whole[:second - 30] + whole[second - 2:second],
                            f"{path}, line 2: 4 fields where the header has 13")):
            with open(path, "wb") as f:
                f.write(data)
            res = run_tool(ANALYZE, self.dir)
            self.assertEqual(res.returncode, 2, res.stderr)
            self.assertIn(says, res.stderr)
            self.assertNotIn("Traceback", res.stderr)
        with open(path, "wb") as f:
            f.write(whole)
        summary = os.path.join(self.dir, "runs", "box2d_r0.4_chi0.4_1", "summary.json")
        with open(summary, "r+") as f:
            f.truncate(30)
        res = run_tool(ANALYZE, self.dir)
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn(f"{summary}: not JSON", res.stderr)

    def test_survival_panels_out_of_range_are_refused(self):
        # (r = nan or chi = 7 picked the nearest r or chi all the same, under that caption)
        for args in (["--survival-r", "nan"], ["--survival-r", "-5"], ["--survival-r", "0"],
                     ["--survival-r", "1.5"], ["--chi", "7"], ["--chi", "nan"], ["--chi", "1"],
                     ["--survival-chi", "0,7"], ["--survival-chi", "0,nan"]):
            res = run_tool(ANALYZE, self.dir, *args)
            self.assertEqual(res.returncode, 2, args)
            self.assertIn(args[0] + " ", res.stderr)
            self.assertFalse(os.path.exists(os.path.join(self.dir, "report.md")), args)
        self.assertEqual(run_tool(ANALYZE, self.dir, "--survival-r", "1", "--chi", "0")
                         .returncode, 0)

    def test_a_comma_list_with_an_empty_entry_is_refused(self):
        # ("0,,0.4" was read as 0,0.4, the empty entry skipped without a word)
        for text in ("0,,0.4", "0,0.4,", ",0.4", "0, ,0.4"):
            with self.assertRaises(ValueError) as e:
                cd.parse_float_list(text, "--survival-chi")
            self.assertEqual(str(e.exception),
                             f"--survival-chi: '{text}' has an empty entry: give a comma list")
            res = run_tool(ANALYZE, self.dir, "--survival-chi", text)
            self.assertEqual(res.returncode, 2, text)
            self.assertIn(f"--survival-chi: '{text}' has an empty entry", res.stderr)
            self.assertFalse(os.path.exists(os.path.join(self.dir, "report.md")), text)
        self.assertEqual(cd.parse_float_list(" 0, 0.2 ,0.4 ", "--survival-chi"), [0, 0.2, 0.4])

    def test_a_row_of_an_unknown_engine_is_refused_naming_its_line(self):
        # (a box3d row was analysed as one more engine, with figures of its own)
        path = os.path.join(self.dir, "results.csv")
        rows = make_sweep(self.dir)
        rows.append(write_run(self.dir, "box3d", 1.0, 0.0, 0, 1.6, 1.6, 3, 0.0))
        write_results(self.dir, rows)
        says = f"{path}, line 11: unknown engine 'box3d' (clogsim's engines are box2d, edmd)"
        with self.assertRaises(cd.DataError) as e:
            cd.load_sweep(self.dir)
        self.assertEqual(str(e.exception), says)
        res = run_tool(ANALYZE, self.dir)
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn(says, res.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "report.md")))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "figures")))

    def test_a_run_without_arches_adds_nothing_to_the_added_disks_per_arch(self):
        # clogsim leaves added_per_arch empty (0 / 0) for a run that removed no arch; with its
        # run folder missing as well, it dropped the (r, chi) point of Fig. 5b and printed "-"
        # as the report's 'added per arch', although it adds 0 disks and 0 arches to the sums.
        import analyze
        from unittest import mock

        def n_a(with_empty_run):
            """N_a at r = 0.4, chi = 0.4: the points of Fig. 5b and the report's column."""
            with tempfile.TemporaryDirectory() as d:
                rows = [write_run(d, "box2d", 0.4, 0.4, 0, 3.0, 2.0, 4, 0.5)]
                if with_empty_run:  # realization 1: no folder under runs/
                    rows.append(dict(rows[0], realization=1, seed=101, arches_removed=0,
                                     added_per_arch=""))
                write_results(d, rows)
                a = analyze.Analysis(d, cd.load_sweep(d), 0.4, 0.4, [0.4])
                figures = []
                with mock.patch.object(cd, "save_figure",
                                       lambda fig, *_: figures.append(fig) or []):
                    a.fig_arches("box2d")
                points = [list(c.lines[0].get_ydata()) for c in figures[0].axes[1].containers]
                a.plt.close(figures[0])
                (row,) = [x for x in a.engine_report("box2d")
                          if x.startswith("| 0.4 | 0.4 |") and " ± " in x]  # flow and arches
                return points, row.split("|")[-2].strip()

        self.assertEqual(n_a(False), ([[0.5]], "0.500"))  # 2 added disks in 4 arches
        self.assertEqual(n_a(True), n_a(False))

    def test_bad_arguments_are_refused(self):
        res = run_tool(ANALYZE, os.path.join(self.dir, "nowhere"))
        self.assertEqual(res.returncode, 2)
        self.assertIn("no such folder", res.stderr)
        with tempfile.TemporaryDirectory() as empty:
            res = run_tool(ANALYZE, empty)
            self.assertEqual(res.returncode, 2)
            self.assertIn("no results.csv", res.stderr)
            with open(os.path.join(empty, "results.csv"), "w") as f:
                f.write(",".join(COLUMNS) + "\n")
            res = run_tool(ANALYZE, empty)
            self.assertEqual(res.returncode, 2)
            self.assertIn("no results", res.stderr)
        self.assertEqual(run_tool(ANALYZE).returncode, 2)
        self.assertEqual(run_tool(ANALYZE, self.dir, "--bogus").returncode, 2)
        self.assertEqual(run_tool(ANALYZE, self.dir, "--engine", "edmd").returncode, 2)
        self.assertEqual(run_tool(ANALYZE, self.dir, "--survival-chi", "a,b").returncode, 2)
        res = run_tool(ANALYZE, "--help")
        self.assertEqual(res.returncode, 0)
        self.assertIn("0.065 % and 99.35 %", res.stdout)


class CrosscheckTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def report(self):
        with open(os.path.join(self.dir, "crosscheck.md")) as f:
            return f.read()

    def test_identical_engines_agree(self):
        write_results(self.dir, make_sweep(self.dir, "box2d") + make_sweep(self.dir, "edmd"))
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir)
        self.assertEqual(res.returncode, 0, res.stderr)
        text = self.report()
        self.assertIn("10000 resamples", text)
        self.assertIn("r = 0.4, chi = 0.4: **agree**", text)
        # Two realizations per engine at r = 1, chi = 0.4: the verdict says it is preliminary.
        self.assertIn("r = 1, chi = 0.4: **agree, preliminary** (", text)
        self.assertNotIn("r = 0.4, chi = 0.4: **agree, preliminary**", text)
        self.assertIn("| Q_P [1/s] (median Q, chi = 0) | ≈ 1.57 | 1.600 | 1.600 |", text)
        self.assertIn("| Q_tilde/Q_P at r = 0.4, chi = 0.4 (the optimum) | ≈ 1.5 | 1.500 | "
                      "1.500 |", text)
        self.assertIn("| Q_tilde/Q_P at r = 1, chi = 0.4 | = 1 - chi = 0.6 | 0.600 | 0.600 |",
                      text)
        for ext in ("png", "svg"):
            self.assertTrue(os.path.isfile(
                os.path.join(self.dir, "figures", f"crosscheck_survival.{ext}")))

    def test_shifted_engine_differs_and_the_statistics_are_scipys(self):
        from scipy import stats
        write_results(self.dir, make_sweep(self.dir, "box2d") +
                      make_sweep(self.dir, "edmd", shift=5.0))
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir)
        self.assertEqual(res.returncode, 0, res.stderr)
        text = self.report()
        self.assertIn("r = 0.4, chi = 0.4: **differ** (the 95 % intervals of the median "
                      "Q_tilde do not overlap", text)
        mw = stats.mannwhitneyu([2.0, 2.2, 2.6, 3.0], [7.0, 7.2, 7.6, 8.0],
                                alternative="two-sided")
        self.assertIn(f"| {mw.statistic:g}, {mw.pvalue:.3g} |", text)
        lo, hi = cd.bootstrap_median_ci([2.0, 2.2, 2.6, 3.0])
        self.assertIn(f"2.4000 [{lo:.4f}, {hi:.4f}]", text)

    def test_mann_whitney_p_is_exact_with_or_without_ties(self):
        from scipy import stats
        # Two fully separated samples of 8 and 10: the exact two-sided p is 2 / C(18, 8), with
        # or without ties inside a sample (for the tied one scipy's default gives the normal
        # approximation, about ten times larger).
        low = [1.0 + 0.1 * i for i in range(10)]
        high = [5.0 + 0.1 * i for i in range(8)]
        tied = high[:-1] + [high[0]]
        for y in (high, tied):
            res = crosscheck.mann_whitney(low, y)
            self.assertAlmostEqual(res.pvalue, 2.0 / math.comb(18, 8), delta=1e-15)
            self.assertEqual(res.statistic, 0.0)
        self.assertGreater(stats.mannwhitneyu(low, tied, alternative="two-sided").pvalue,
                           5 * 2.0 / math.comb(18, 8))
        # Small samples with a tie across them, enumerated by hand: x = [1, 2], y = [2, 3].
        # Mid-ranks 1, 2.5, 2.5, 4, so U of x = (1 + 2.5) - 3 = 0.5. Over the C(4, 2) = 6
        # splits U is 0.5, 0.5, 2, 2, 3.5, 3.5 (|U - 2| = 1.5 four times, 0 twice):
        # P(|U - 2| >= 1.5) = 4 / 6.
        res = crosscheck.mann_whitney([1.0, 2.0], [2.0, 3.0])
        self.assertEqual(res.statistic, 0.5)
        self.assertAlmostEqual(res.pvalue, 4.0 / 6.0, delta=1e-15)
        # One value against two (a configuration with a single realization): U of [1] is 0, and
        # of the 3 splits 2 are as far from the centre 1: p = 2 / 3.
        self.assertAlmostEqual(crosscheck.mann_whitney([1.0], [2.0, 3.0]).pvalue, 2.0 / 3.0,
                               delta=1e-15)
        # Beyond MW_EXACT_MAX_SPLITS splits: the normal approximation.
        big_x, big_y = [float(i) for i in range(0, 40, 2)], [float(i) for i in range(1, 41, 2)]
        self.assertGreater(math.comb(40, 20), crosscheck.MW_EXACT_MAX_SPLITS)
        self.assertAlmostEqual(crosscheck.mann_whitney(big_x, big_y).pvalue,
                               stats.mannwhitneyu(big_x, big_y, alternative="two-sided",
                                                  method="asymptotic").pvalue, delta=1e-15)

    def test_signed_rank_p_is_exact_with_ties_and_zeros(self):
        from scipy import stats
        # Without ties it is scipy's exact signed-rank test.
        for n, shift in ((3, 0.0), (6, 0.3), (8, 0.0), (8, 1.0), (12, 0.2)):
            x = [math.sin(7.0 * i) for i in range(n)]
            y = [math.cos(5.0 * i) + shift for i in range(n)]
            res = crosscheck.signed_rank(x, y)
            ref = stats.wilcoxon(y, x, method="exact")
            self.assertAlmostEqual(res.pvalue, ref.pvalue, delta=1e-12, msg=n)
        # Eight positive differences: the smallest two-sided p, 2 / 2^8.
        self.assertEqual(crosscheck.signed_rank([0.0] * 8, [1.0 + i for i in range(8)]).pvalue,
                         2.0 / 256)
        # Ties and a zero, by hand: differences 1, 1, -1, 2 (and 0, dropped) have mid-ranks
        # 2, 2, 2, 4, T = 8 about a centre of 5; of the 16 sign patterns, those with a rank sum
        # <= 2 or >= 8 are 0, 2 (3 ways), 8 (3 ways) and 10: p = 8 / 16.
        res = crosscheck.signed_rank([0.0] * 5, [1.0, 1.0, -1.0, 2.0, 0.0])
        self.assertEqual((res.statistic, res.pvalue), (8.0, 0.5))
        self.assertTrue(math.isnan(crosscheck.signed_rank([1.0, 2.0], [1.0, 2.0]).pvalue))
        with self.assertRaises(ValueError):
            crosscheck.signed_rank([0.0] * 21, [1.0] * 21)

    def test_arches_are_compared_side_by_side(self):
        from scipy import stats

        def shaped(n_disks, max_angle):
            a = arch(0, max_angle)
            a["disks"] = [{"id": k} for k in range(n_disks)]
            return a

        box = [[shaped(3, 150.0), shaped(3, 190.0)], [shaped(4, 170.0), shaped(2, 0.0)]]
        box[1][1]["max_angle_deg"] = None  # two disks: no inner angle
        edmd = [[shaped(3, 160.0)], [shaped(5, 175.0), shaped(3, 165.0)]]
        # skipped, as in analyze; at 7.5 s, where the rule fires (last exit 2.5 s, 8 s run)
        unfound = dict(shaped(3, 100.0), found=False, time=7.5)
        rows = []
        for engine, per_run in (("box2d", box), ("edmd", edmd)):
            for i, records in enumerate(per_run):
                rows.append(write_run(self.dir, engine, 0.4, 0.4, i, 3.0, 2.0, len(records),
                                      0.0, arch_records=records + [unfound], duration=8.0))
        write_results(self.dir, rows)
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir)
        self.assertEqual(res.returncode, 0, res.stderr)
        text = self.report()
        # box2d: 4 arches of 3, 3, 4, 2 disks; angles 150, 190, 170 (quartiles 160, 170, 180),
        # one weak of three. edmd: 3 arches of 3, 5, 3 disks; angles 160, 175, 165.
        ks = stats.ks_2samp([150.0, 190.0, 170.0], [160.0, 175.0, 165.0])
        self.assertIn("| 0.4 | 0.4 | 4 / 3 | 3.00 / 3.67 | 170.0 [160.0, 180.0] | "
                      f"165.0 [162.5, 170.0] | 33 % / 0 % | {ks.statistic:.3f}, "
                      f"{ks.pvalue:.3g} |", text)
        self.assertIn("![arch angles](figures/crosscheck_arch_angles.png)", text)
        for ext in ("png", "svg"):
            self.assertTrue(os.path.isfile(
                os.path.join(self.dir, "figures", f"crosscheck_arch_angles.{ext}")))

    def test_what_ends_the_clogs_side_by_side(self):
        # box2d: exits at 0.5 and 1 s, then removals at 6 and 11 s with no exit after either (the
        # first failed, the last is neither). edmd: the clog from 1 to 3 s broken by an exit, a
        # removal at 8.5 s that lets 2 originals out (9.0, 9.2 s), then a clog still running at
        # the 12 s end (censored). Clogs of 1 s that ended: 2 by the rule / 1 of 2 by an exit.
        rows = [write_run(self.dir, "box2d", 0.4, 0.0, 0, 1.0, 1.0, 2, 0.0, duration=12.0,
                          exits=[(0.5, "original"), (1.0, "original")]),
                write_run(self.dir, "edmd", 0.4, 0.0, 0, 1.0, 1.0, 1, 0.0, duration=12.0,
                          exits=[(t, "original") for t in (0.5, 1.0, 3.0, 3.5, 9.0, 9.2)])]
        write_results(self.dir, rows)
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir)
        self.assertEqual(res.returncode, 0, res.stderr)
        text = self.report()
        self.assertIn("## What ends the clogs", text)
        for row in ("| 0.4 | 0 | clogs >= 1 s broken by the kicks (pooled) | 0 of 2 | 1 of 2 | |",
                    "| 0.4 | 0 | share of the clogs >= 1 s broken by the kicks | 0.000 | 0.500 | 1 |",
                    "| 0.4 | 0 | removals letting originals out, per run | 0.000 | 1.000 | 1 |",
                    "| 0.4 | 0 | removals failing to (the next came first), per run | 1.000 | "
                    "0.000 | 1 |",
                    "| 0.4 | 0 | originals out per removal that let them out | - | 2.000 | - |"):
            self.assertIn(row, text)

    def test_with_adds_another_sweep_if_it_is_the_same_experiment(self):
        other = os.path.join(self.dir, "other")
        os.makedirs(other)
        write_results(self.dir, make_sweep(self.dir, "box2d"))
        edmd = make_sweep(other, "edmd")
        write_results(other, edmd)
        ini = "[run]\nduration = 150\n[sweep]\nengines = {}\n[{}]\ntime_step = {}\n"
        with open(os.path.join(self.dir, "sweep.ini"), "w") as f:
            f.write(ini.format("box2d", "box2d", "0.001"))
        with open(os.path.join(other, "sweep.ini"), "w") as f:
            f.write(ini.format("edmd", "edmd", "5"))  # engines' own sections may differ
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir, "--with", other)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("r = 0.4, chi = 0.4: **agree**", self.report())
        self.assertIn(f"with `{other}`: 18 runs", self.report())
        # Without --with there is nothing to compare.
        run_tool(CROSSCHECK, "--report-only", "--out", self.dir)
        self.assertIn("incomplete (only box2d)", self.report())
        # Another duration is another experiment.
        with open(os.path.join(other, "sweep.ini"), "w") as f:
            f.write(ini.format("edmd", "edmd", "5").replace("150", "20"))
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir, "--with", other)
        self.assertEqual(res.returncode, 2)
        self.assertIn("run.duration = 20 there, 150 in", res.stderr)
        with open(os.path.join(other, "sweep.ini"), "w") as f:
            f.write(ini.format("edmd", "edmd", "5"))
        # Other seeds are other realizations.
        edmd[4]["seed"] += 1
        write_results(other, edmd)
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir, "--with", other)
        self.assertEqual(res.returncode, 2)
        self.assertIn("r = 0.4, chi = 0.4, realization 1 has seed 102 on edmd and 101 on box2d",
                      res.stderr)
        # A run in both folders is refused.
        write_results(other, make_sweep(other, "edmd") + make_sweep(other, "box2d"))
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir, "--with", other)
        self.assertEqual(res.returncode, 2)
        self.assertIn("box2d r = 1, chi = 0, realization 0 is also in", res.stderr)
        # Two folders that run one engine must run it alike: their runs are pooled.
        third = os.path.join(self.dir, "third")
        os.makedirs(third)
        half = len(edmd) // 2
        write_results(other, make_sweep(other, "edmd")[:half])
        write_results(third, make_sweep(third, "edmd")[half:])
        with open(os.path.join(third, "sweep.ini"), "w") as f:
            f.write(ini.format("edmd", "edmd", "5"))
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir, "--with", other,
                       "--with", third)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(third, "sweep.ini"), "w") as f:
            f.write(ini.format("edmd", "edmd", "6"))
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir, "--with", other,
                       "--with", third)
        self.assertEqual(res.returncode, 2)
        self.assertIn(f"--with {third}: edmd.time_step = 6 there, 5 in {other}: not the same "
                      "edmd engine", res.stderr)
        # A sweep with no finished run yet adds nothing; a folder that is no sweep is refused.
        write_results(other, [])
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir, "--with", other)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn(f"--with {other}: no finished run yet", res.stderr)
        self.assertIn("incomplete (only box2d)", self.report())
        os.remove(os.path.join(other, "sweep.ini"))
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir, "--with", other)
        self.assertEqual(res.returncode, 2)
        self.assertIn("no sweep.ini there", res.stderr)

    def test_a_missing_engine_is_incomplete(self):
        write_results(self.dir, make_sweep(self.dir, "box2d"))
        res = run_tool(CROSSCHECK, "--report-only", "--out", self.dir)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("incomplete (only box2d)", self.report())

    def test_runs_the_sweep_with_the_config_and_resumes(self):
        # A stand-in for clogsim: records its arguments and writes a finished sweep.
        fake = os.path.join(self.dir, "fake-clogsim")
        log = os.path.join(self.dir, "calls.log")
        out = os.path.join(self.dir, "xc")
        with open(fake, "w") as f:
            f.write(textwrap.dedent(f"""\
                #!{sys.executable}
                import sys
                sys.path.insert(0, {HERE!r})
                import test_analysis as t
                open({log!r}, "a").write(" ".join(sys.argv[1:]) + "\\n")
                out = sys.argv[sys.argv.index("--out") + 1]
                t.write_results(out, t.make_sweep(out, "box2d") + t.make_sweep(out, "edmd"))
                """))
        os.chmod(fake, 0o755)
        args = ["--r", "0.4,1", "--chi", "0,0.4", "--realizations", "3", "--out", out,
                "--duration", "20", "--jobs", "2", "--set", "box2d.time_step=0.0005",
                "--set", "experiment.clog_time=5"]
        res = run_tool(CROSSCHECK, *args, env={"CLOGSIM_BIN": fake})
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(out, "crosscheck.ini")) as f:
            config = f.read()
        for line in ("[sweep]", "engines = box2d, edmd", "size_ratios = 0.4, 1",
                     "mixing_ratios = 0, 0.4", "realizations = 3", "base_seed = 1", "[run]",
                     "duration = 20", "[box2d]", "time_step = 0.0005", "[experiment]",
                     "clog_time = 5"):
            self.assertIn(line + "\n", config)
        with open(log) as f:
            self.assertEqual(f.read(), f"sweep {os.path.join(out, 'crosscheck.ini')} --out "
                                       f"{out} --jobs 2\n")
        self.assertTrue(os.path.isfile(os.path.join(out, "crosscheck.md")))
        # Resuming with the same arguments runs the sweep again; other settings are refused.
        self.assertEqual(run_tool(CROSSCHECK, *args, env={"CLOGSIM_BIN": fake}).returncode, 0)
        res = run_tool(CROSSCHECK, *(args[:5] + ["4"] + args[6:]), env={"CLOGSIM_BIN": fake})
        self.assertEqual(res.returncode, 2)
        self.assertIn("exists with other settings", res.stderr)

    def test_settings_the_sweep_refuses_leave_no_crosscheck_ini(self):
        # A stand-in for clogsim that checks as the sweep does, before it writes anything, then
        # claims the folder (sweep.ini) and writes a finished sweep. The refused command used to
        # leave its crosscheck.ini, and the corrected one was refused as "other settings".
        fake = os.path.join(self.dir, "checking-clogsim")
        with open(fake, "w") as f:
            f.write(textwrap.dedent(f"""\
                #!{sys.executable}
                import os, shutil, sys
                sys.path.insert(0, {HERE!r})
                import test_analysis as t
                config, out = sys.argv[2], sys.argv[sys.argv.index("--out") + 1]
                if "= abc" in open(config).read():
                    sys.stderr.write("clogsim: experiment.n_disks = abc is not a whole number")
                    sys.exit(2)
                shutil.copy(config, os.path.join(out, "sweep.ini"))
                t.write_results(out, t.make_sweep(out, "box2d") + t.make_sweep(out, "edmd"))
                """))
        os.chmod(fake, 0o755)
        out = os.path.join(self.dir, "xc")
        args = ["--r", "0.4", "--chi", "0,0.4", "--realizations", "3", "--out", out]
        for folder_there in (False, True):
            if folder_there:
                os.makedirs(out)
            res = run_tool(CROSSCHECK, *args, "--set", "experiment.n_disks=abc",
                           env={"CLOGSIM_BIN": fake})
            self.assertEqual(res.returncode, 2, res.stderr)
            self.assertIn("refused its settings", res.stderr)
            self.assertFalse(os.path.exists(os.path.join(out, crosscheck.CONFIG_NAME)))
            self.assertEqual(os.path.isdir(out), folder_there)  # a folder it made is removed
        res = run_tool(CROSSCHECK, *args, "--set", "experiment.n_disks=30",
                       env={"CLOGSIM_BIN": fake})
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertTrue(os.path.isfile(os.path.join(out, crosscheck.CONFIG_NAME)))
        # Once the sweep has accepted it, the folder's settings hold.
        res = run_tool(CROSSCHECK, *args, "--set", "experiment.n_disks=40",
                       env={"CLOGSIM_BIN": fake})
        self.assertEqual(res.returncode, 2)
        self.assertIn("exists with other settings", res.stderr)
        # Without CLOGSIM_BIN nothing is written either.
        res = run_tool(CROSSCHECK, *args[:-1], os.path.join(self.dir, "z"),
                       env={"CLOGSIM_BIN": ""})
        self.assertEqual(res.returncode, 2)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "z")))

    def test_a_failing_sweep_passes_its_status_on(self):
        fake = os.path.join(self.dir, "failing")
        with open(fake, "w") as f:
            f.write("#!/bin/sh\nexit 3\n")
        os.chmod(fake, 0o755)
        res = run_tool(CROSSCHECK, "--r", "0.4", "--chi", "0.4", "--realizations", "1",
                       "--out", os.path.join(self.dir, "x"), env={"CLOGSIM_BIN": fake})
        self.assertEqual(res.returncode, 3)
        self.assertIn("resume", res.stderr)

    def test_bad_arguments_are_refused(self):
        out = ["--out", self.dir]
        bad = [
            [],                                                          # no --out
            out,                                                         # no --r etc.
            out + ["--r", "0.4", "--chi", "0.4"],                        # no --realizations
            out + ["--r", "x", "--chi", "0.4", "--realizations", "2"],
            out + ["--r", "1.5", "--chi", "0.4", "--realizations", "2"],
            out + ["--r", "0.4", "--chi", "1", "--realizations", "2"],
            out + ["--r", "0.4", "--chi", "0.4", "--realizations", "0"],
            out + ["--r", "0.4", "--chi", "0.4", "--realizations", "2", "--set", "novalue"],
            out + ["--r", "0.4", "--chi", "0.4", "--realizations", "2", "--set", "sweep.x=1"],
            out + ["--r", "0.4", "--chi", "0.4", "--realizations", "2", "--jobs", "0"],
            out + ["--report-only", "--engines", "box2d"],
            # an empty entry (skipped without a word: the sweep was run, /bin/false, status 1)
            out + ["--r", "0.4,,1", "--chi", "0.4", "--realizations", "2"],
            out + ["--r", "0.4", "--chi", "0,0.4,", "--realizations", "2"],
            out + ["--r", "0.4", "--chi", "0.4", "--realizations", "2", "--engines",
                   "box2d,,edmd"],
            # an engine clogsim does not have (the sweep refused it only once started)
            out + ["--r", "0.4", "--chi", "0.4", "--realizations", "2", "--engines",
                   "box2d,box3d"],
        ]
        for args in bad:
            res = run_tool(CROSSCHECK, *args, env={"CLOGSIM_BIN": "/bin/false"})
            self.assertEqual(res.returncode, 2, args)
        res = run_tool(CROSSCHECK, "--report-only", "--out", os.path.join(self.dir, "none"))
        self.assertEqual(res.returncode, 2)
        self.assertIn("no such folder", res.stderr)
        res = run_tool(CROSSCHECK, "--r", "0.4", "--chi", "0.4", "--realizations", "1",
                       "--out", os.path.join(self.dir, "y"), env={"CLOGSIM_BIN": ""})
        self.assertEqual(res.returncode, 2)
        self.assertIn("CLOGSIM_BIN", res.stderr)


@unittest.skipUnless(os.environ.get("CLOGSIM_TEST_BINARY"), "CLOGSIM_TEST_BINARY not set")
class ThroughTheBinaryTest(unittest.TestCase):
    def test_commands_run_through_clogsim(self):
        binary = os.environ["CLOGSIM_TEST_BINARY"]
        env = dict(os.environ, CLOGSIM_PY_DIR=PY)
        for cmd in ("analyze", "crosscheck", "clog-statics"):
            res = subprocess.run([binary, cmd, "--help"], capture_output=True, text=True,
                                 env=env, timeout=120)
            self.assertEqual(res.returncode, 0, res.stderr)
            self.assertIn(f"clogsim {cmd}", res.stdout)
        res = subprocess.run([binary, "analyze", "/nonexistent/sweep"], capture_output=True,
                             text=True, env=env, timeout=120)
        self.assertEqual(res.returncode, 2)
        self.assertIn("no such folder", res.stderr)

    def test_crosscheck_runs_both_real_engines(self):
        # End to end on the real binary and engines (a tiny silo: 30 disks, 1 s): the sweep
        # must accept the event-driven engine, and the report must compare the two engines.
        binary = os.environ["CLOGSIM_TEST_BINARY"]
        env = dict(os.environ, CLOGSIM_PY_DIR=PY)
        out = tempfile.mkdtemp(prefix="clogsim_xc_real_")
        try:
            res = subprocess.run(
                [binary, "crosscheck", "--r", "0.4", "--chi", "0", "--realizations", "2",
                 "--out", out, "--jobs", "2", "--set", "run.duration=1",
                 "--set", "experiment.n_disks=30", "--set", "experiment.settle_time=0.5"],
                capture_output=True, text=True, env=env, timeout=600)
            self.assertEqual(res.returncode, 0, res.stdout + res.stderr)
            with open(os.path.join(out, "results.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(sorted((r["engine"], r["realization"]) for r in rows),
                             [("box2d", "0"), ("box2d", "1"), ("edmd", "0"), ("edmd", "1")])
            seeds = {(r["engine"], r["realization"]): r["seed"] for r in rows}
            self.assertEqual(seeds[("box2d", "0")], seeds[("edmd", "0")])
            with open(os.path.join(out, "crosscheck.md")) as f:
                report = f.read()
            self.assertIn("| 0.4 | 0 | 2 / 2 |", report)
            # Two realizations per engine: a verdict, marked preliminary.
            self.assertRegex(report, r"r = 0\.4, chi = 0: \*\*(agree|differ), preliminary\*\*")
        finally:
            shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    cd.ensure_scientific_python(__file__)
    unittest.main()
