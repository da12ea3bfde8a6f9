"""heliest-magcal on simulated readings (numpy, seeded) with a known hard iron b, soft iron W and
noise: b and W recovered within bounds derived from the noise, the coverage refusal, bad input.

The bounds, to first order, for N readings uniform over the sphere and radial noise sigma' in the
corrected space (sigma' <= sigma * the largest singular value of W): the residual of a reading in
direction u is F u^T E u - u^T W db, with E the symmetric part of W_fit W^-1 - I. Least squares over
the sphere (E[u_i^4] = 1/5, E[u_i^2 u_j^2] = 1/15) gives var(E_ii) = 6 sigma'^2 / (F^2 N),
var(E_ij) = (15/4) sigma'^2 / (F^2 N), cov(db) = 3 sigma'^2 / N (W^T W)^-1. The checks allow 5 of
these standard deviations (the algebraic fit is not the optimal geometric one; 5 sigma leaves room
for that and a false-alarm rate of 6e-7 per figure under the normal approximation)."""
import os
import subprocess
import sys
import tomllib
import unittest

import numpy as np

from common import TOOLS, main, scratch
from heliest_tools.ellipsoid import calibrate, coverage
from heliest_tools.sensor_csv import write_sensor_csv

F = 0.5          # gauss
SIGMA = 0.003    # gauss per axis, raw readings
N = 2000
B_TRUE = np.array([0.12, -0.31, 0.07])
# symmetric positive definite soft iron, singular values 0.8 .. 1.25
_R = np.linalg.qr(np.random.default_rng(3).normal(size=(3, 3)))[0]
W_TRUE = _R @ np.diag([0.8, 1.0, 1.25]) @ _R.T


def readings(rng, n=N, planar=False):
    u = rng.normal(size=(n, 3))
    if planar:  # rotation about one axis only: the directions in a plane (plus a little tilt)
        u[:, 2] = 0.02 * rng.normal(size=n)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    m = (F * u) @ np.linalg.inv(W_TRUE).T + B_TRUE
    return m + SIGMA * rng.normal(size=m.shape)


def write(path, m):
    t = 1_000_000 + np.arange(m.shape[0]) * 10_000
    write_sensor_csv(path, [("magnetometer", t, {f"mag_{a}_gauss": m[:, i] for i, a in enumerate("xyz")})])


def run_tool(*args):
    return subprocess.run([sys.executable, os.path.join(TOOLS, "heliest-magcal"), *args], capture_output=True,
                          text=True)


class MagcalOnSimulatedReadings(unittest.TestCase):
    def test_recovers_hard_and_soft_iron_within_the_noise_bounds(self):
        m = readings(np.random.default_rng(12))
        b, w, f = calibrate(m, F)
        sp = SIGMA * np.linalg.svd(W_TRUE, compute_uv=False).max()
        e = w @ np.linalg.inv(W_TRUE)
        e = 0.5 * (e + e.T) - np.eye(3)
        sd_diag = sp / F * np.sqrt(6 / N)
        sd_off = sp / F * np.sqrt(15 / (4 * N))
        sd_b = np.sqrt(3 / N * np.diag(np.linalg.inv(W_TRUE.T @ W_TRUE))) * sp
        for i in range(3):
            for j in range(3):
                self.assertLess(abs(e[i, j]), 5 * (sd_diag if i == j else sd_off), f"E[{i},{j}] = {e[i, j]}")
        for i in range(3):
            self.assertLess(abs(b[i] - B_TRUE[i]), 5 * sd_b[i], f"b[{i}] {b[i]} vs {B_TRUE[i]} (sd {sd_b[i]})")
        # the fitted W is symmetric (the settings' soft_iron convention) with det > 0
        self.assertTrue(np.allclose(w, w.T, atol=1e-12))
        self.assertGreater(np.linalg.det(w), 0)

    def test_command_line_residual_coverage_and_snippet(self):
        d = scratch("magcal")
        path = os.path.join(d, "rotations.csv")
        m = readings(np.random.default_rng(5))
        write(path, m)
        p = run_tool(path, "--toml", "--field-gauss", str(F))
        self.assertEqual(p.returncode, 0, p.stderr)
        out = p.stdout
        # the residual after is the noise's: radial noise sigma' / F, about SIGMA / F (0.6 %)
        after = float(out.split("after ")[1].split(" %")[0]) / 100
        before = float(out.split("before ")[1].split(" %")[0]) / 100
        sp_min = SIGMA * np.linalg.svd(W_TRUE, compute_uv=False).min()
        sp_max = SIGMA * np.linalg.svd(W_TRUE, compute_uv=False).max()
        self.assertGreater(after, 0.8 * sp_min / F)
        self.assertLess(after, 1.2 * sp_max / F)
        self.assertGreater(before, 10 * after)
        cov = float(out.split("coverage: ")[1].split(" %")[0]) / 100
        self.assertGreater(cov, 0.95)  # 2000 uniform directions reach all 100 cells
        snippet = tomllib.loads(out[out.index("# heliest-magcal:"):])["magnetometer"]
        hard, soft = np.array(snippet["hard_iron"]), np.array(snippet["soft_iron"])
        self.assertEqual(soft.shape, (3, 3))
        b, w, _ = calibrate(m, F)
        np.testing.assert_allclose(hard, b, rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(soft, w, rtol=1e-5, atol=1e-6)

    def test_rotation_about_one_axis_is_refused(self):
        d = scratch("magcal")
        path = os.path.join(d, "planar.csv")
        write(path, readings(np.random.default_rng(9), planar=True))
        p = run_tool(path, "--toml")
        self.assertEqual(p.returncode, 3)
        self.assertIn("refused", p.stderr)
        self.assertNotIn("[magnetometer]", p.stdout)

    def test_coverage_measure(self):
        rng = np.random.default_rng(1)
        u = rng.normal(size=(5000, 3))
        self.assertAlmostEqual(coverage(u)[1], 1 / 3, delta=0.02)
        hemi = u * np.sign(u[:, 2:3])  # upper half only
        self.assertTrue(0.5 <= coverage(hemi)[0] <= 0.65)  # the cells on the equator count as reached

    def test_bad_input(self):
        d = scratch("magcal")
        zero = os.path.join(d, "zero.csv")
        write(zero, np.zeros((50, 3)))
        p = run_tool(zero)
        self.assertEqual(p.returncode, 1)
        self.assertIn("every magnetometer reading is zero", p.stderr)
        old = os.path.join(d, "v1.csv")
        with open(old, "w") as f:
            f.write("time_tag_s,kind,a,b,c\n")
        p = run_tool(old)
        self.assertEqual(p.returncode, 1)
        self.assertIn("v1.csv:1: not a heliest sensor CSV version 2", p.stderr)
        self.assertNotIn("Traceback", p.stderr)


if __name__ == "__main__":
    main()
