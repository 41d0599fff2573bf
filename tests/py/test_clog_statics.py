"""tools/py/clog_statics.py: the least residual forces of a pile, worked by hand on inclines
(tan(theta) of the weight without friction, sin(theta) with friction but no rolling resistance,
for a disk of either size), on a stack whose residual can sit on either disk (the arch's least
share), and against pile_statics.stands (zero residual exactly where it says the pile stands; the
same rows without slack, so a check of the slack's bookkeeping rather than an independent
solver); then end to end on a clog record staged in a narrow hopper: a disk wedged in the
aperture, a disk rolling off it, moving and spinning disks left out, Box2D's wall skin, and
records cut short or written without velocities."""
import contextlib
import io
import json
import math
import os
import shutil
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools",
                                "py"))
import clogsim_data  # noqa: E402

clogsim_data.ensure_scientific_python(__file__)
import numpy as np  # noqa: E402

import clog_statics as cst  # noqa: E402
import pile_statics as ps  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_pile_statics import R, UP, floor as incline  # noqa: E402  (a floor tilted by theta)


class ResidualTest(unittest.TestCase):
    def residual(self, pos, walls, gap, mu, rho):
        pos = np.array(pos, float)
        rad = np.full(len(pos), R)
        cs = ps.contacts(pos, rad, walls, gap)
        return cs, cst.residuals(cs, rad ** 2, UP, mu, rho)

    def test_a_frictionless_incline_leaves_tan_theta_of_the_weight(self):
        # N n + r = w up with n = (-sin, cos): |r_x| + |r_y| = N sin + |w - N cos|, least at
        # N = w / cos (below 45 degrees): w tan(theta).
        for theta in (0.0, 0.1, 0.3, 0.6):
            n = np.array([-math.sin(theta), math.cos(theta)])
            _, r = self.residual([R * n], incline(theta), 1e-6, 0.0, 0.0)
            self.assertAlmostEqual(r[0], math.tan(theta), delta=1e-7)

    def test_a_rough_incline_without_rolling_resistance_leaves_sin_theta(self):
        # Friction (mu = 2) holds the force (N = w cos, |T| = w sin) but the torque needs T = 0:
        # the torque excess w sin is cheaper than the frictionless residual w tan. Both slopes,
        # so that both torque rows are used.
        for theta in (0.1, 0.3, -0.1, -0.3):
            n = np.array([-math.sin(theta), math.cos(theta)])
            _, r = self.residual([R * n], incline(theta), 1e-6, 2.0, 0.0)
            self.assertAlmostEqual(r[0], abs(math.sin(theta)), delta=1e-7)

    def test_each_residual_is_over_the_disk_s_own_weight(self):
        # a disk of half the radius (a quarter of the weight) on the same frictionless incline
        theta = 0.2
        n = np.array([-math.sin(theta), math.cos(theta)])
        d = np.array([math.cos(theta), math.sin(theta)])
        pos = np.array([R * n, 0.5 * R * n + 0.5 * d])
        rad = np.array([R, 0.5 * R])
        r = cst.residuals(ps.contacts(pos, rad, incline(theta), 1e-6), rad ** 2, UP, 0.0, 0.0)
        self.assertAlmostEqual(r[0], math.tan(theta), delta=1e-7)
        self.assertAlmostEqual(r[1], math.tan(theta), delta=1e-7)

    def test_the_arch_carries_the_least_share_of_the_least_total(self):
        # disk 1 on top of disk 0, nothing under disk 0: the least total is both weights, and it
        # can sit on both disks or all on disk 0 (disk 1 resting on it). Charged to the arch
        # first: disk 1 as the arch needs nothing; disk 0 as the arch needs both weights.
        pos = np.array([[0.0, 0.0], [0.0, 2.0 * R]])
        rad = np.full(2, R)
        cs = ps.contacts(pos, rad, [], 1e-6)
        on_1 = cst.residuals(cs, rad ** 2, UP, 0.5, 1e-4, arch=[1])
        on_0 = cst.residuals(cs, rad ** 2, UP, 0.5, 1e-4, arch=[0])
        self.assertLess(on_1[1], cst.UNBALANCED)
        self.assertAlmostEqual(on_1.sum(), 2.0, delta=1e-7)
        self.assertAlmostEqual(on_0[0], 1.0, delta=1e-7)
        self.assertAlmostEqual(on_0.sum(), 2.0, delta=1e-7)

    def test_under_some_load_from_its_neighbours_a_squeezed_disk_stands(self):
        # disk 0 against a vertical wall, disk 1 beside it, both in the air. The least total
        # leaves each disk its own weight (a squeeze would cost disk 1 more than it saves disk
        # 0), so disk 0 as the arch needs its weight; with disk 1's residual free, disk 1 can
        # press disk 0 on the wall (N >= w / (2 mu)) and friction on both sides holds it.
        pos = np.array([[0.0, 0.0], [-2.0 * R, 0.0]])
        rad = np.full(2, R)
        wall = [(np.array([R, -1.0]), np.array([R, 1.0]))]
        cs = ps.contacts(pos, rad, wall, 1e-6)
        strict = cst.residuals(cs, rad ** 2, UP, 0.5, 1e-4, arch=[0])
        alone = cst.residuals(cs, rad ** 2, UP, 0.5, 1e-4, arch=[0], alone=True)
        self.assertAlmostEqual(strict[0], 1.0, delta=1e-6)  # up to the margin of the least total
        self.assertLess(alone[0], cst.UNBALANCED)
        # and without friction no load holds it
        alone = cst.residuals(cs, rad ** 2, UP, 0.0, 0.0, arch=[0], alone=True)
        self.assertAlmostEqual(alone[0], 1.0, delta=1e-7)

    def test_the_residual_is_zero_exactly_where_the_pile_stands(self):
        gap = 1e-8 * R
        a = np.array([0.0, R + gap])
        b = a + (2.0 * R + gap) * np.array([0.5, math.cos(math.pi / 6.0)])
        x = b[0] + R + gap
        pair_walls = incline(0.0) + [(np.array([x, 0.0]), np.array([x, 1.0]))]
        theta = 0.05
        n = np.array([-math.sin(theta), math.cos(theta)])
        scenes = [
            ([[0.0, R]], incline(0.0), 0.5, 1e-4),
            ([R * n], incline(theta), 2.0, 0.999 * math.tan(theta)),
            ([R * n], incline(theta), 2.0, 1.001 * math.tan(theta)),
            ([R * n], incline(theta), 0.0, 1.001 * math.tan(theta)),  # the tilt, at any mu
            ([a, b], pair_walls, 0.99, 1e-6),
            ([a, b], pair_walls, 1.01, 1e-6),
            ([a, b], pair_walls, 0.5, 0.0358),
            ([a, b], pair_walls, 0.5, 0.0366),
        ]
        answers = []
        for pos, walls, mu, rho in scenes:
            cs, r = self.residual(pos, walls, 1e-6, mu, rho)
            stands = ps.stands(cs, np.full(len(pos), R ** 2), UP, mu, rho)
            self.assertEqual(bool(r.max() <= cst.UNBALANCED), stands, (pos, mu, rho, r))
            answers.append(stands)
        self.assertEqual(answers, [True, False, True, True, False, True, False, True])


class ClogRecordTest(unittest.TestCase):
    """A hopper whose aperture (half width 0.05 m) is narrower than a disk: disk 0 is wedged
    between the two hopper walls, disk 1 rests on it 10 degrees off its top (it rolls off), disk
    2 hangs in the air, far from everything."""

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="clogsim-clog-statics-")
        with open(os.path.join(self.dir, "config.ini"), "w") as f:
            f.write("[silo]\naperture_half_width = 0.05\n[material]\nfriction = 0.5\n")
        w = np.array([0.45, 1.36]) / math.hypot(0.45, 1.36)  # the right hopper wall's direction
        inward = np.array([-w[1], w[0]])
        y0 = (R - (0.0 - 0.05) * inward[0]) / inward[1]  # wedged: R from both walls
        tilt = math.radians(10.0)
        self.positions = [(0.0, y0), (2.0 * R * math.sin(tilt), y0 + 2.0 * R * math.cos(tilt)),
                          (0.0, 3.0)]

    def tearDown(self):
        shutil.rmtree(self.dir)

    def rows(self, arch, moving=(), spinning=(), rest_speed=None):
        disks = [{"id": k, "radius": R, "species": "original", "x": x, "y": y,
                  "vx": 1e-3 if k in moving else 0.0, "vy": 0.0,
                  "omega": 0.1 if k in spinning else 0.0}
                 for k, (x, y) in enumerate(self.positions)]
        rec = {"index": 0, "time": 7.5, "found": True, "disks": [disks[k] for k in arch],
               "all": disks}
        with open(os.path.join(self.dir, "arches.jsonl"), "w") as f:
            f.write(json.dumps(rec) + "\n")
        return cst.clog_rows(self.dir, 1e-6, 1e-4, rest_speed)

    def test_the_wedged_disk_stands_and_the_one_on_it_does_not(self):
        [r] = self.rows(arch=[0])
        self.assertEqual((r["moving"], r["in_contact"], r["free"]), (0, 2, 1))
        self.assertEqual(r["unbalanced"], 1)  # disk 1
        self.assertEqual((r["arch_moving"], r["arch_unbalanced"]), (0, 0))
        [r] = self.rows(arch=[0, 1])
        self.assertEqual(r["arch_unbalanced"], 1)
        self.assertGreater(r["arch_residual"], 0.1)

    def test_moving_disks_are_left_out_with_the_support_they_give(self):
        [r] = self.rows(arch=[0], moving=[1])
        self.assertEqual((r["moving"], r["unbalanced"], r["arch_unbalanced"]), (1, 0, 0))
        [r] = self.rows(arch=[0, 1], moving=[0])  # disk 1 now rests on nothing at rest
        self.assertEqual((r["moving"], r["in_contact"], r["free"]), (1, 0, 2))
        self.assertEqual((r["arch_moving"], r["arch_unbalanced"]), (1, 1))

    def test_a_spin_alone_makes_a_disk_move_and_a_rest_speed_can_allow_it(self):
        [r] = self.rows(arch=[0], spinning=[1])
        self.assertEqual((r["moving"], r["unbalanced"]), (1, 0))
        [r] = self.rows(arch=[0], moving=[1], rest_speed=1e-2)  # 1 mm/s is at rest here
        self.assertEqual((r["moving"], r["unbalanced"]), (0, 1))
        # the rim speed counts, not the spin: 0.1 rad/s on R = 0.065 m is 6.5 mm/s
        [r] = self.rows(arch=[0], spinning=[1], rest_speed=1e-2)
        self.assertEqual(r["moving"], 0)
        [r] = self.rows(arch=[0], spinning=[1], rest_speed=5e-3)
        self.assertEqual(r["moving"], 1)

    def test_the_residual_total_is_in_large_disk_weights(self):
        # without friction: disk 0 still wedged (it stands), a disk of half the radius against the
        # steep right hopper wall (75.5 degrees: it needs its whole weight, a quarter of disk 0's)
        with open(os.path.join(self.dir, "config.ini"), "w") as f:
            f.write("[silo]\naperture_half_width = 0.05\n[material]\nfriction = 0\n")
        w = np.array([0.45, 1.36]) / math.hypot(0.45, 1.36)
        inward = np.array([-w[1], w[0]])
        small = np.array([0.05, 0.0]) + 0.5 * w + 0.5 * R * inward
        disks = [{"id": 0, "radius": R, "x": self.positions[0][0], "y": self.positions[0][1]},
                 {"id": 1, "radius": 0.5 * R, "x": small[0], "y": small[1]}]
        with open(os.path.join(self.dir, "arches.jsonl"), "w") as f:
            f.write(json.dumps({"index": 0, "time": 1.0, "found": True, "disks": [disks[0]],
                                "all": disks}) + "\n")
        [r] = cst.clog_rows(self.dir, 1e-6, 0.0)
        self.assertEqual((r["in_contact"], r["unbalanced"], r["arch_unbalanced"]), (2, 1, 0))
        self.assertAlmostEqual(r["residual_weights"], 0.25, delta=1e-7)

    def squeeze(self):
        """Disk 0 moves, far off; disk 1 (the arch) hangs against the right silo wall, disk 2
        beside it: strict, the arch needs its weight; lenient, disk 2 can press it on the wall."""
        self.positions = [(0.0, 2.0), (0.5 - R, 3.0), (0.5 - 3.0 * R, 3.0)]
        return self.rows(arch=[1], moving=[0])

    def test_strict_and_lenient_differ_on_a_record_with_a_mover_ahead_of_the_arch(self):
        [r] = self.squeeze()
        self.assertEqual((r["moving"], r["arch_moving"], r["in_contact"]), (1, 0, 2))
        self.assertEqual((r["arch_unbalanced"], r["arch_unbalanced_alone"]), (1, 0))
        self.assertGreater(r["arch_residual"], 0.99)
        self.assertLess(r["arch_residual_alone"], cst.UNBALANCED)
        self.assertTrue(r["velocities"])

    def test_a_problem_without_an_answer_is_named_and_left_out(self):
        saved = cst.SOLVERS
        cst.SOLVERS = (("highs", {"time_limit": 0.0}),)  # no solver gets to answer
        try:
            [r] = self.squeeze()
        finally:
            cst.SOLVERS = saved
        self.assertTrue(r["failed"])
        self.assertIsNone(r["unbalanced"])
        self.assertIsNone(r["arch_unbalanced"])

    def test_an_answer_with_numerical_difficulties_is_not_taken(self):
        # HiGHS status 4 ("numerical difficulties") comes with some x: the next solver of SOLVERS
        # is asked instead, and the answer is the one the first would have given.
        [want] = self.squeeze()
        real = cst.linprog
        calls = []

        def troubled(*args, **kwargs):
            r = real(*args, **kwargs)
            calls.append(r.status)
            if len(calls) % 2 == 1:  # the first solver of every problem
                r.status, r.x = 4, r.x + 5.0
            return r
        before = cst.FALLBACKS[0]
        cst.linprog = troubled
        try:
            [r] = self.squeeze()
        finally:
            cst.linprog = real
        self.assertEqual(len(calls), 6)  # three problems, each solved twice
        self.assertEqual(cst.FALLBACKS[0] - before, 3)
        for k in ("unbalanced", "arch_unbalanced", "arch_unbalanced_alone"):
            self.assertEqual(r[k], want[k], k)
        self.assertAlmostEqual(r["arch_residual"], want["arch_residual"], delta=1e-9)

    def test_main_counts_the_arches_that_stand_either_way(self):
        self.squeeze()
        out = io.StringIO()
        argv = sys.argv
        sys.argv = ["clog_statics.py", self.dir]
        try:
            with contextlib.redirect_stdout(out):
                cst.main()
        finally:
            sys.argv = argv
        self.assertIn("1 clogs with an arch (0 more without an answer): 0 with an arch disk "
                      "moving; of the other 1, the arch stands in 0 (in 1 under some load",
                      out.getvalue())
        self.assertIn("1 of them with velocities", out.getvalue())

    def main(self, *args):
        """(exit status, stdout, stderr) of clog_statics.main on these arguments."""
        out, err, argv = io.StringIO(), io.StringIO(), sys.argv
        sys.argv = ["clog_statics.py", *args]
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                try:
                    cst.main()
                    status = 0
                except SystemExit as e:
                    status = e.code
        finally:
            sys.argv = argv
        return status, out.getvalue(), err.getvalue()

    def test_main_refuses_a_gap_that_is_no_fraction_and_a_csv_it_cannot_write(self):
        # A NaN or negative gap found no contact (every arch unbalanced, exit status 0); a --csv
        # into a missing folder failed with a traceback after the table was printed.
        self.squeeze()
        self.assertEqual(self.main(self.dir)[0], 0)
        for gap in ("nan", "-1", "2"):
            status, out, err = self.main(self.dir, "--gap", gap)
            self.assertEqual(status, 2, gap)
            self.assertEqual(out, "", gap)
            self.assertIn(f"--gap {gap}: a fraction of the smaller radius", err)
        missing = os.path.join(self.dir, "nowhere", "x.csv")
        status, out, err = self.main(self.dir, "--csv", missing)
        self.assertEqual((status, out), (2, ""))
        self.assertIn(f"--csv {missing}: the folder", err)
        self.assertNotIn("Traceback", err)

    def test_main_refuses_a_rho_or_rest_speed_out_of_range(self):
        # Neither was checked: a NaN or negative --rest-speed took no disk at rest and a negative
        # --rho was weighed (exit status 0), a NaN or infinite --rho stopped in linprog with a
        # traceback.
        self.squeeze()
        rho = "a rolling resistance (a tangent), finite and 0 or more"
        for option, value, says in (("--rho", "nan", rho), ("--rho", "inf", rho),
                                    ("--rho", "-1", rho),
                                    ("--rest-speed", "nan", "a speed in m/s, 0 or more"),
                                    ("--rest-speed", "-1", "a speed in m/s, 0 or more")):
            status, out, err = self.main(self.dir, option, value)
            self.assertEqual((status, out), (2, ""), (option, value, err))
            self.assertIn(f"{option} {value}: {says}", err)
            self.assertNotIn("Traceback", err)
        # 0 is meaningful for both (torques balanced exactly; the engine's sleepers), and so is
        # an infinite rest speed (every disk at rest, box2d's default)
        for option, value in (("--rho", "0"), ("--rest-speed", "0"), ("--rest-speed", "inf")):
            status, out, err = self.main(self.dir, option, value)
            self.assertEqual(status, 0, (option, value, err))

    def test_a_damaged_config_or_record_is_refused_naming_it(self):
        # A config.ini of one line 'garbage' was read as the defaults (another silo, another
        # friction: other answers, exit status 0); a record without "all" was a KeyError.
        self.squeeze()
        path = os.path.join(self.dir, "arches.jsonl")
        with open(path) as f:
            rec = json.load(f)
        with open(os.path.join(self.dir, "config.ini"), "w") as f:
            f.write("garbage\n")
        status, out, err = self.main(self.dir)
        self.assertEqual((status, out), (2, ""))
        self.assertIn(os.path.join(self.dir, "config.ini") + ":1: expected 'name = value'", err)
        with open(os.path.join(self.dir, "config.ini"), "w") as f:  # (setUp's again)
            f.write("[silo]\naperture_half_width = 0.05\n[material]\nfriction = 0.5\n")
        bad_id = dict(rec, all=[dict(rec["all"][0], id=3.7)] + rec["all"][1:])
        for record, says in (({k: v for k, v in rec.items() if k != "all"}, 'no "all" list'),
                             (dict(rec, all=[]), 'the "all" list of the clogged state is empty'),
                             (dict(rec, all=5), '"all" is not a list'),
                             (bad_id, '"all"[0]: the id 3.7 is not a whole number'),
                             ({k: v for k, v in rec.items() if k != "time"}, '"time" = None')):
            with open(path, "w") as f:
                f.write(json.dumps(rec) + "\n" + json.dumps(record) + "\n")
            with self.assertRaises(clogsim_data.DataError) as e:
                cst.clog_rows(self.dir, 1e-6, 1e-4)
            self.assertIn(f"{path}, line 2: {says}", str(e.exception))
            status, out, err = self.main(self.dir)
            self.assertEqual(status, 2, says)
            self.assertIn(f"{path}, line 2: {says}", err)

    def test_box2d_walls_have_their_skin_and_its_disks_all_count_at_rest(self):
        skin = 0.01
        with open(os.path.join(self.dir, "config.ini"), "w") as f:
            f.write("[run]\nengine = box2d\n[silo]\naperture_half_width = 0.05\n"
                    f"[box2d]\nedge_radius = {skin}\n")
        w = np.array([0.45, 1.36]) / math.hypot(0.45, 1.36)
        inward = np.array([-w[1], w[0]])
        y0 = (R + skin - (0.0 - 0.05) * inward[0]) / inward[1]  # wedged in the skin
        self.positions = [(0.0, y0), (0.0, 3.0)]
        [r] = self.rows(arch=[0], moving=[0, 1])  # Box2D's velocities are never 0
        self.assertEqual((r["moving"], r["in_contact"], r["free"]), (0, 1, 1))
        self.assertEqual((r["arch_moving"], r["arch_unbalanced"]), (0, 0))
        with open(os.path.join(self.dir, "config.ini"), "w") as f:  # the same on edmd: no skin
            f.write("[silo]\naperture_half_width = 0.05\n")
        [r] = self.rows(arch=[0])
        self.assertEqual((r["in_contact"], r["arch_unbalanced"]), (0, 1))

    def test_only_a_last_line_cut_short_is_left_out(self):
        self.rows(arch=[0])
        path = os.path.join(self.dir, "arches.jsonl")
        with open(path) as f:
            line = f.read()
        with open(path, "w") as f:
            f.write(line + line[:40])
        self.assertEqual(len(cst.clog_rows(self.dir, 1e-6, 1e-4)), 1)
        with open(path, "w") as f:
            f.write(line[:40] + "\n" + line)
        with self.assertRaises(clogsim_data.DataError) as e:  # (main: exit status 2)
            cst.clog_rows(self.dir, 1e-6, 1e-4)
        self.assertIn(path + ", line 1: not a JSON record", str(e.exception))

    def test_a_record_without_velocities_takes_every_disk_at_rest(self):
        self.rows(arch=[0])
        path = os.path.join(self.dir, "arches.jsonl")
        with open(path) as f:
            rec = json.load(f)
        for d in rec["all"]:
            del d["vx"], d["vy"], d["omega"]
        with open(path, "w") as f:
            f.write(json.dumps(rec) + "\n")
        [r] = cst.clog_rows(self.dir, 1e-6, 1e-4)
        self.assertEqual((r["moving"], r["unbalanced"]), (0, 1))


if __name__ == "__main__":
    unittest.main()
