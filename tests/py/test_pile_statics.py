"""tools/py/pile_statics.py on scenes whose answer is known: a disk on a floor, on an incline,
hovering above a floor, and the leaning pair of tests/events/test_group_statics.cpp."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools",
                                "py"))
import clogsim_data  # noqa: E402

clogsim_data.ensure_scientific_python(__file__)
import numpy as np  # noqa: E402

import pile_statics as ps  # noqa: E402

UP = np.array([0.0, 1.0])
R = 0.065


def floor(angle=0.0):
    d = np.array([math.cos(angle), math.sin(angle)])
    return [(-2.0 * d, 2.0 * d)]


class PileStaticsTest(unittest.TestCase):
    def check(self, pos, walls, gap, mu, rho):
        pos = np.array(pos, float)
        rad = np.full(len(pos), R)
        return ps.stands(ps.contacts(pos, rad, walls, gap), rad ** 2, UP, mu, rho)

    def test_a_disk_on_a_floor_stands(self):
        self.assertTrue(self.check([[0.0, R]], floor(), 1e-6, 0.5, 1e-4))
        self.assertTrue(self.check([[0.0, R]], floor(), 1e-6, 0.0, 0.0))

    def test_a_disk_on_an_incline_needs_a_rolling_resistance_of_tan_theta(self):
        theta = 0.05
        n = np.array([-math.sin(theta), math.cos(theta)])
        for mu in (0.5, 2.0):  # friction alone cannot stop it rolling
            self.assertFalse(self.check([R * n], floor(theta), 1e-6, mu, 0.999 * math.tan(theta)))
            self.assertTrue(self.check([R * n], floor(theta), 1e-6, mu, 1.001 * math.tan(theta)))

    def test_a_gap_counts_as_contact_only_below_the_threshold(self):
        above = [[0.0, R * (1.0 + 1e-4)]]
        self.assertFalse(self.check(above, floor(), 1e-5, 0.5, 1e-4))
        self.assertTrue(self.check(above, floor(), 1e-3, 0.5, 1e-4))

    def test_the_leaning_pair(self):
        # Disk 0 on a floor, disk 1 on it (30 degrees from the vertical) and against a wall:
        # standing for mu >= 1 without rolling resistance, at mu = 0.5 from rho = 0.0362.
        gap = 1e-8 * R
        a = np.array([0.0, R + gap])
        b = a + (2.0 * R + gap) * np.array([0.5, math.cos(math.pi / 6.0)])
        x = b[0] + R + gap
        walls = floor() + [(np.array([x, 0.0]), np.array([x, 1.0]))]
        self.assertFalse(self.check([a, b], walls, 1e-6, 0.99, 1e-6))
        self.assertTrue(self.check([a, b], walls, 1e-6, 1.01, 1e-6))
        self.assertFalse(self.check([a, b], walls, 1e-6, 0.5, 0.0358))
        self.assertTrue(self.check([a, b], walls, 1e-6, 0.5, 0.0366))
        # Without the wall disk 1 rolls off: nothing holds it at any rolling resistance below mu.
        self.assertFalse(self.check([a, b], floor(), 1e-6, 0.5, 0.1))


if __name__ == "__main__":
    unittest.main()
