"""heliest-allan on a static record from the simulator's own sensor model (SensorSuite) with known
intensities: the fitted N (gyro sigma_r, accelerometer sigma_q) and K (gyro sigma_w) within three
times an upper bound on their standard errors.

The bound (heliest_tools/allan_fit.py): the fit is linear in the Allan variances, the variance at
cluster size m of n samples has relative standard error 2 / sqrt(2 (n/m - 1)), and
sd(fit) <= sum |coefficient| sd(variance) whatever their correlation. It is computed here from the
TRUE intensities, not from the fit. Three such bounds (a conservative standard deviation) give a
false-alarm rate below 0.3 % per figure under the normal approximation: 9 figures, below 2.4 % for
this seed; the seed is fixed, so the result is deterministic."""
import os
import subprocess
import sys
import tomllib

import numpy as np

from common import TOOLS, main, scratch
import unittest

from heliest_tools import allan, allan_fit
from heliest_tools.imu_series import select

SIM = sys.argv.pop(1) if len(sys.argv) > 1 and not sys.argv[1].startswith("-") else None
SIGMA_R, SIGMA_W, SIGMA_Q = 0.005, 0.001, 0.02  # rad/s/sqrt(Hz), rad/s/sqrt(s), m/s/sqrt(s)
SECONDS, RATE = 3000, 50  # 150 000 samples; the gyro crossover at sqrt(3) sigma_r / sigma_w = 8.7 s


class AllanOnSimulatedImu(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if SIM is None:
            raise unittest.SkipTest("no simulator program given")
        d = scratch("allan")
        cls.results = {}
        for kind in ("imu", "imu_rate"):
            path = os.path.join(d, f"static_{kind}.csv")
            subprocess.run([SIM, path, str(SECONDS), str(RATE), str(SIGMA_R), str(SIGMA_W), str(SIGMA_Q), "7", kind],
                           check=True)
            s = select(path)
            cls.results[kind] = (s, allan.analyse(s, with_b=False), path)

    def bounds(self, s, res, axis, true):
        r = res[axis]
        n = s.gyro.shape[0]
        m = np.round(r["taus"] / s.period_s)
        return allan_fit.rel_bound(r["taus"], n, m, true, with_b=False)

    def test_gyro_recovers_sigma_r_and_sigma_w(self):
        s, res, _ = self.results["imu"]
        true = {"N": SIGMA_R, "K": SIGMA_W}
        for axis in ("gyro_x", "gyro_y", "gyro_z"):
            f = res[axis]["fit"]
            b = self.bounds(s, res, axis, true)
            with self.subTest(axis=axis):
                self.assertLess(abs(f["N"] / SIGMA_R - 1), 3 * b["N"], f"N {f['N']} bound {b['N']}")
                self.assertLess(abs(f["K"] / SIGMA_W - 1), 3 * b["K"], f"K {f['K']} bound {b['K']}")
                self.assertTrue(res[axis]["k_identified"])
                # the bounds are tight enough to mean something
                self.assertLess(b["N"], 0.02)
                self.assertLess(b["K"], 0.25)

    def test_accelerometer_recovers_sigma_q_and_no_rate_random_walk(self):
        s, res, _ = self.results["imu"]
        for axis in ("accel_x", "accel_y", "accel_z"):
            f = res[axis]["fit"]
            b = self.bounds(s, res, axis, {"N": SIGMA_Q, "K": 0.0})
            with self.subTest(axis=axis):
                self.assertLess(abs(f["N"] / SIGMA_Q - 1), 3 * b["N"])
                # no accelerometer bias walk in the model: an upper bound, not an identified K
                self.assertFalse(res[axis]["k_identified"])

    def test_rates_and_increments_agree(self):
        # imu_rate rows are the same samples as rates: the same figures (to the printing's precision)
        _, a, _ = self.results["imu"]
        _, b, _ = self.results["imu_rate"]
        for axis in allan.AXES:
            self.assertAlmostEqual(a[axis]["fit"]["N"], b[axis]["fit"]["N"], delta=1e-6 * a[axis]["fit"]["N"])

    def test_command_line_prints_the_settings_snippet(self):
        _, _, path = self.results["imu"]
        png = os.path.join(scratch("allan"), "allan.png")
        out = subprocess.run([sys.executable, os.path.join(TOOLS, "heliest-allan"), path, "--toml", "--plot", png,
                              "--no-bias-instability"], check=True, capture_output=True, text=True).stdout
        self.assertIn("[attitude]", out)
        self.assertIn("[translation]", out)
        # the snippet is TOML with the settings' tables and keys
        snippet = tomllib.loads(out[out.index("# heliest-allan:"):])
        vals = {**snippet["attitude"], **snippet["translation"]}
        self.assertEqual(sorted(vals), ["sigma_q", "sigma_r", "sigma_w"])
        self.assertAlmostEqual(vals["sigma_r"] / SIGMA_R, 1, delta=0.02)
        self.assertAlmostEqual(vals["sigma_w"] / SIGMA_W, 1, delta=0.5)
        self.assertAlmostEqual(vals["sigma_q"] / SIGMA_Q, 1, delta=0.02)
        self.assertGreater(os.path.getsize(png), 10000)

    def test_bad_input_is_a_clear_error(self):
        d = scratch("allan")
        bad = os.path.join(d, "bad.csv")
        with open(bad, "w") as f:
            f.write("# heliest-sensor-csv 2\ntime_us,kind,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_mps,"
                    "dv_y_mps,dv_z_mps\n1000,imu,0.01,0,0,0,0,0,-0.098\n2000,imu,0.01,0,x,0,0,0,-0.098\n")
        p = subprocess.run([sys.executable, os.path.join(TOOLS, "heliest-allan"), bad], capture_output=True, text=True)
        self.assertEqual(p.returncode, 1)
        self.assertIn("bad.csv:4: column 'dtheta_y_rad': not a number: 'x'", p.stderr)
        self.assertNotIn("Traceback", p.stderr)


if __name__ == "__main__":
    main()
