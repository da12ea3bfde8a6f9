"""compare.py, the agreement statistics of docs/real-data.md, against rotations built independently:
axis-angle (Rodrigues) matrices whose angle is known by construction."""
import math
import sys
import unittest

import numpy as np

import common  # noqa: F401  (the tools' package on the path)
from heliest_tools import compare


def rodrigues(axis, angle):
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def euler_of(r):
    """ZYX Euler angles of a body-to-NED matrix (docs/conventions.md), away from pitch +-90 deg."""
    return math.atan2(r[2, 1], r[2, 2]), -math.asin(r[2, 0]), math.atan2(r[1, 0], r[0, 0])


class RotationZyx(unittest.TestCase):
    def test_matches_the_product_of_elementary_rotations(self):
        rng = np.random.default_rng(1)
        for _ in range(50):
            roll, pitch, yaw = rng.uniform(-3, 3), rng.uniform(-1.5, 1.5), rng.uniform(-3, 3)
            expect = rodrigues([0, 0, 1], yaw) @ rodrigues([0, 1, 0], pitch) @ rodrigues([1, 0, 0], roll)
            got = compare.rotation_zyx(np.array([roll]), np.array([pitch]), np.array([yaw]))[0]
            np.testing.assert_allclose(got, expect, atol=1e-12)


class RotationAngle(unittest.TestCase):
    def test_recovers_a_known_rotation_angle_tiny_to_large(self):
        rng = np.random.default_rng(2)
        for angle in (0.0, 1e-9, 1e-6, 0.01, 0.5, 2.0, math.pi - 1e-6):
            base = rodrigues(rng.normal(size=3), rng.uniform(0, 3))
            other = base @ rodrigues(rng.normal(size=3), angle)
            a = compare.rotation_zyx(*[np.array([x]) for x in euler_of(base)])
            b = compare.rotation_zyx(*[np.array([x]) for x in euler_of(other)])
            got = compare.rotation_angle(a, b)[0]
            self.assertAlmostEqual(got, angle, delta=1e-9 + 1e-9 * angle, msg=f"angle {angle}")

    def test_tilt_ignores_heading_and_sees_tilt(self):
        base = rodrigues([0.3, -0.2, 1.0], 0.7)
        yawed = rodrigues([0, 0, 1], 0.4) @ base  # a heading change about NED down
        tilted = rodrigues([1, 0, 0], 0.05) @ base  # a tilt about NED north
        b = base[None]
        self.assertAlmostEqual(compare.tilt_angle(b, yawed[None])[0], 0.0, delta=1e-12)
        self.assertAlmostEqual(compare.tilt_angle(b, tilted[None])[0], 0.05, delta=1e-12)


class Matching(unittest.TestCase):
    def test_nearest_within_the_gap(self):
        j = compare.match_times(np.array([0.0, 1.04, 2.5, 3.0]), np.array([0.0, 1.0, 2.0, 3.01]), 0.05)
        self.assertEqual(list(j), [0, 1, -1, 3])

    def test_heading_wraps(self):
        d = compare.heading_difference(np.array([math.pi - 0.01]), np.array([-math.pi + 0.01]))
        self.assertAlmostEqual(d[0], -0.02, delta=1e-12)

    def test_stats(self):
        s = compare.stats(np.array([3.0, -4.0, np.nan]))
        self.assertEqual(s["n"], 2)
        self.assertAlmostEqual(s["rms"], math.sqrt(12.5))
        self.assertEqual(s["max"], 4.0)


class Agreement(unittest.TestCase):
    def test_counts_only_what_the_estimator_has(self):
        """Rows before the attitude is aligned (mode 0) and before navigation (mode < 2) carry no
        attitude or position: a correct estimate behind them must agree exactly."""
        from heliest_tools.real_data import agreement

        t = np.arange(6) * 0.01
        ref = {"time_us": (t * 1e6).astype(np.int64), "roll_rad": np.full(6, 0.1), "pitch_rad": np.full(6, -0.2),
               "yaw_rad": np.full(6, 1.0), "north_m": np.arange(6.0), "east_m": np.zeros(6), "down_m": np.zeros(6)}
        est = {"time[s]": t, "mode": np.array([0, 0, 1, 1, 2, 2]),
               "phi[rad]": np.array([0, 0, 0.1, 0.1, 0.1, 0.1]), "theta[rad]": np.array([0, 0, -0.2, -0.2, -0.2, -0.2]),
               "psi[rad]": np.array([0, 0, 1.0, 1.0, 1.0, 1.0]), "north[m]": np.array([0, 0, 0, 0, 4.0, 5.0]),
               "east[m]": np.zeros(6), "down[m]": np.zeros(6)}
        a = agreement(est, ref)
        self.assertEqual(a["attitude_samples"], 4)
        self.assertAlmostEqual(a["attitude_deg"]["max"], 0.0, delta=1e-9)
        self.assertEqual(a["horizontal_m"]["n"], 2)
        self.assertAlmostEqual(a["horizontal_m"]["max"], 0.0, delta=1e-12)


if __name__ == "__main__":
    sys.exit(0 if unittest.main(exit=False).result.wasSuccessful() else 1)
