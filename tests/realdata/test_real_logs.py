"""The six public PX4 logs through tools/ulog-import, heliest-allan and heliest-magcal, checked
against oracles that do not come from the tools: physics (at rest the specific force has the norm
of gravity and gives the tilt PX4 estimated; Earth's field is 0.22 to 0.67 gauss), the log's own
bookkeeping (EKF2 records one ekf2_timestamps row per IMU sample, so the samples missing from
sensor_combined are the difference), and the receiver's own accuracy (PX4's EKF2 position, which
fuses the GPS, within three times eph of the fixes). Skips when the logs are absent."""
import math
import os
import subprocess
import sys
import unittest

import numpy as np

from common import LOGS, TOOLS, main, realdata_dir, scratch
from heliest_tools import frames
from heliest_tools.imu_series import select
from heliest_tools.sensor_csv import read_reference_csv, read_sensor_csv

G0 = 9.80665


def tool(name, *args):
    return subprocess.run([sys.executable, os.path.join(TOOLS, name), *args], capture_output=True, text=True)


class RealLogs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = scratch("real")
        cls.runs = {}
        for stem in LOGS:
            out = os.path.join(cls.dir, stem)
            p = tool("ulog-import", os.path.join(realdata_dir(), stem + ".ulg"), out, "--summary", out + ".summary")
            cls.runs[stem] = p

    def csv(self, stem):
        return read_sensor_csv(os.path.join(self.dir, stem + ".csv"))

    def ref(self, stem, kind="reference"):
        return read_reference_csv(os.path.join(self.dir, f"{stem}.{kind}.csv"))

    def test_every_log_imports(self):
        for stem, p in self.runs.items():
            with self.subTest(log=stem):
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertNotIn("Traceback", p.stderr)
        for stem in ("sample", "battery_brownout"):
            self.assertIn("no GPS", self.runs[stem].stderr)
        self.assertIn("decimated", self.runs["motor_failure"].stderr)
        self.assertTrue(os.path.exists(os.path.join(self.dir, "sample_logging_tagged_and_default_params.groundtruth.csv")))

    def test_sitl_drops_match_ekf2_bookkeeping(self):
        from pyulog import ULog
        stem = "sample_logging_tagged_and_default_params"
        u = ULog(os.path.join(realdata_dir(), stem + ".ulg"), ["ekf2_timestamps", "sensor_combined"])
        n = {d.name: d.data["timestamp"].size for d in u.data_list}
        expected = n["ekf2_timestamps"] - n["sensor_combined"]
        with open(os.path.join(self.dir, stem + ".summary")) as f:
            row = next(line for line in f if line.startswith("sensor_combined "))
        reported = int(row.split()[-1])
        self.assertGreater(expected, 0.2 * n["ekf2_timestamps"])  # the README's "a quarter"
        self.assertLess(abs(reported - expected), 0.01 * n["ekf2_timestamps"], f"{reported} vs {expected}")

    def test_at_rest_the_accelerometer_gives_gravity_and_px4s_tilt(self):
        # (the SITL log with its dropped quarter has no 100 consecutive samples: the other SITL log)
        for stem in ("sample", "sample_log_small", "sample_px4_events"):
            with self.subTest(log=stem):
                s = select(os.path.join(self.dir, stem + ".csv"), rest=True)
                self.assertGreater(s.seconds, 2.0)
                f = s.accel.mean(axis=0)
                self.assertLess(abs(np.linalg.norm(f) - G0), 0.3)
                # at rest f_b = -R^T g: roll = atan2(-f_y, -f_z), pitch = atan2(f_x, |(f_y, f_z)|)
                roll, pitch = math.atan2(-f[1], -f[2]), math.atan2(f[0], math.hypot(f[1], f[2]))
                ref, _ = self.ref(stem)
                inside = (ref["time_us"] >= s.t_us[0]) & (ref["time_us"] <= s.t_us[-1])
                self.assertLess(abs(np.degrees(roll - np.mean(ref["roll_rad"][inside]))), 2.0)
                self.assertLess(abs(np.degrees(pitch - np.mean(ref["pitch_rad"][inside]))), 2.0)

    def test_magnetometer_sees_earths_field(self):
        for stem in ("sample", "sample_log_small", "sample_px4_events", "motor_failure"):
            with self.subTest(log=stem):
                m = self.csv(stem)["magnetometer"]
                norm = np.linalg.norm(np.stack([m[f"mag_{a}_gauss"] for a in "xyz"]), axis=0)
                self.assertTrue(np.all((norm > 0.22 * 0.8) & (norm < 0.67 * 1.2)), f"{norm.min()} .. {norm.max()}")

    def test_gps_fixes_agree_with_px4s_position_within_their_accuracy(self):
        for stem in ("sample_px4_events", "motor_failure"):
            with self.subTest(log=stem):
                g = self.csv(stem)["gps"]
                ref, meta = self.ref(stem)
                self.assertIsNotNone(meta["origin"])
                ned = frames.geodetic_to_ned(g["lat_deg"], g["lon_deg"], g["alt_m"], meta["origin"])
                n = np.interp(g["time_us"], ref["time_us"], ref["north_m"], left=np.nan, right=np.nan)
                e = np.interp(g["time_us"], ref["time_us"], ref["east_m"], left=np.nan, right=np.nan)
                ok = np.isfinite(n) & np.isfinite(e) & np.isfinite(g["h_acc_m"]) & (g["h_acc_m"] < 5)
                self.assertGreater(np.count_nonzero(ok), 20)
                horiz = np.hypot(ned[ok, 0] - n[ok], ned[ok, 1] - e[ok])
                self.assertTrue(np.all(horiz < 3 * g["h_acc_m"][ok] + 0.5), f"worst {horiz.max():.2f} m")

    def test_sitl_estimate_against_ground_truth(self):
        stem = "sample_logging_tagged_and_default_params"
        ref, _ = self.ref(stem)
        gt, meta = self.ref(stem, "groundtruth")
        self.assertEqual(meta["source"], "groundtruth")
        for c in ("roll_rad", "pitch_rad"):
            x = np.interp(ref["time_us"], gt["time_us"], gt[c])
            self.assertLess(np.max(np.abs(np.degrees(ref[c] - x))), 3.0)

    def test_allan_on_the_longest_rest_of_sample(self):
        p = tool("heliest-allan", os.path.join(self.dir, "sample.csv"), "--rest", "--toml")
        self.assertEqual(p.returncode, 0, p.stderr)
        vals = {}
        for line in p.stdout.splitlines():
            key = line.split("=")[0].strip()
            if key in ("sigma_r", "sigma_w", "sigma_q"):
                vals[key] = float(line.split("=")[1].split("#")[0])
        # MEMS gyros: angle random walk 0.003 .. 0.3 deg/s/sqrt(Hz) (data sheets' range)
        self.assertTrue(math.radians(0.003) < vals["sigma_r"] < math.radians(0.3), vals)
        self.assertTrue(0.0005 < vals["sigma_q"] < 0.05, vals)
        self.assertIn("NOT identified", p.stdout)  # a minute cannot show the rate random walk

    def test_magcal_refuses_what_the_logs_cannot_determine(self):
        for stem in ("sample_log_small", "sample_px4_events", "motor_failure", "battery_brownout"):
            with self.subTest(log=stem):
                p = tool("heliest-magcal", os.path.join(self.dir, stem + ".csv"), "--toml")
                self.assertEqual(p.returncode, 3, p.stdout + p.stderr)
                self.assertIn("refused", p.stderr)


if __name__ == "__main__":
    main(needs_realdata=True)
