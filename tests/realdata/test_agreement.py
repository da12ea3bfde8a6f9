"""heliest on the two shortest public PX4 logs (import, heliest-run with the MEMS preset and what the
log gives, comparison: tools/heliest_tools/real_data.py), against bounds set from the physics and
the sensors, not from heliest's own output:

- sample_log_small.ulg (6.5 s, a real CubeOrange nearly at rest, GPS eph about 2.8 m): at rest the
  tilt of both estimators is the direction of the averaged specific force. The difference comes from
  the accelerometer bias neither removes the same way (EKF2 estimates it, heliest has no state for
  it): the preset allows 0.1 m/s^2, atan(0.1 / 9.81) = 0.58 deg, so tilt RMS within 1 deg. Heading:
  not against EKF2. This bench log's field, rotated to NED with EKF2's own attitude, has a dip of
  about -8 deg where the World Magnetic Model has +75 deg at the fix: the magnetometer reads a
  disturbed field, and EKF2's heading (with its learned field states) sits about 13 deg from what
  the magnetometer says. heliest has no field states: its heading must be the magnetometer's own.
  The oracle is computed here from the raw readings alone: each reading levelled with the
  reference tilt, atan2(-m_y, m_x), plus the WMM declination. The readings scatter by about 3.4 deg;
  the median of heliest minus that heading (319 readings: standard error about 0.25 deg) within 1 deg.
- sample_logging_tagged_and_default_params.ulg (SITL, 11 s on the ground, a quarter of the IMU
  samples dropped by the logger): against the simulator's ground truth, tilt within 1 deg (the
  simulated accelerometer's bias is zero; the rest is the gaps' bridging error at rest, nil), no
  re-initialisation (the longest gap is far below max_imu_gap_us).

Skips (77) when the logs, heliest-run or the Python packages are absent."""
import os
import sys
import unittest

import common

RUN = os.environ.get("HELIEST_RUN")


def run(name):
    from heliest_tools.real_data import run_log

    d = common.realdata_dir()
    preset = os.path.join(common.SOURCE, "configs", "mems.toml")
    return run_log(os.path.join(d, name + ".ulg"), common.scratch("agreement"), RUN, preset,
                   tools_dir=common.TOOLS)


class CalmRealLog(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.r = run("sample_log_small")

    def test_runs(self):
        self.assertNotIn("error", self.r, self.r.get("error"))

    def test_tilt_agrees_with_ekf2(self):
        a = self.r["vs_reference"]
        self.assertGreater(a["attitude_samples"], 500)
        self.assertLess(a["tilt_deg"]["rms"], 1.0, a["tilt_deg"])

    def test_heading_is_the_magnetometers(self):
        import math

        import numpy as np

        from heliest_tools import compare
        from heliest_tools.real_data import read_estimate
        from heliest_tools.sensor_csv import read_reference_csv, read_sensor_csv

        stem = os.path.join(common.scratch("agreement"), "sample_log_small")
        m = read_sensor_csv(stem + ".csv")["magnetometer"]
        ref = read_reference_csv(stem + ".reference.csv")[0]
        est = read_estimate(stem + ".estimate.csv")
        t = np.asarray(m["time_us"], dtype=float) * 1e-6
        j = compare.match_times(t, ref["time_us"] * 1e-6, 0.02)
        k = compare.match_times(t, est["time[s]"], 0.02)
        ok = (j >= 0) & (k >= 0)
        roll, pitch = ref["roll_rad"][j[ok]], ref["pitch_rad"][j[ok]]
        mx, my, mz = (np.asarray(m[c])[ok] for c in ("mag_x_gauss", "mag_y_gauss", "mag_z_gauss"))
        # Levelled: Ry(pitch) Rx(roll) m, its north and east components (docs/conventions.md).
        y_lev = my * np.cos(roll) - mz * np.sin(roll)
        x_lev = mx * np.cos(pitch) + (my * np.sin(roll) + mz * np.cos(roll)) * np.sin(pitch)
        decl = math.radians(self.r["declination"][0])
        heading = np.arctan2(-y_lev, x_lev) + decl
        d = np.degrees(compare.heading_difference(est["psi[rad]"][k[ok]], heading))
        self.assertGreater(len(d), 250)
        self.assertLess(abs(float(np.median(d))), 1.0, (np.median(d), np.std(d)))

    def test_no_reset_and_no_failed_sensor(self):
        c = self.r["counts"]
        self.assertEqual(c["attitude_resets"], 0)
        self.assertEqual(c["reinitialisations"], 0)
        for sensor in ("inclinometers", "compass", "gps"):
            self.assertEqual(c[sensor]["failures"], 0, (sensor, c[sensor]))


class SitlLog(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.r = run("sample_logging_tagged_and_default_params")

    def test_tilt_against_ground_truth(self):
        self.assertNotIn("error", self.r, self.r.get("error"))
        a = self.r["vs_groundtruth"]
        self.assertGreater(a["attitude_samples"], 100)
        self.assertLess(a["tilt_deg"]["rms"], 1.0, a["tilt_deg"])

    def test_no_reinitialisation(self):
        self.assertEqual(self.r["counts"]["reinitialisations"], 0)


if __name__ == "__main__":
    if common.realdata_dir() is None or not RUN or not os.access(RUN, os.X_OK):
        print("skipped: no real-data folder or no heliest-run")
        sys.exit(common.SKIP)
    try:
        import pygeomag  # noqa: F401
        import pyulog  # noqa: F401
    except ImportError as e:
        print(f"skipped: {e}")
        sys.exit(common.SKIP)
    sys.exit(0 if unittest.main(exit=False).result.wasSuccessful() else 1)
