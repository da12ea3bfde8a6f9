"""tools/ulog-import on ULog files with known values: a public PX4 log read with pyulog, its
sensor, GPS and attitude fields overwritten with values chosen here, samples removed, written
back with pyulog's own writer (ULog.write_ulog), imported, and every value compared with what was
put in (a round trip through the file format, in three PX4 generations: the old GPS units, the new
ones and the old float integration intervals). Missing topics: exit 2 without the IMU, a warning
naming the topics without GPS or magnetometer. Skips when the public logs are absent."""
import os
import subprocess
import sys
import unittest

import numpy as np

from common import TOOLS, main, realdata_dir, scratch
from heliest_tools.sensor_csv import read_reference_csv, read_sensor_csv
from heliest_tools.ulog_import import TOPICS

G0 = 9.80665


def _topic(ulog, name):
    return next((d for d in ulog.data_list if d.name == name and d.multi_id == 0), None)


def _keep_rows(d, keep):
    for k in list(d.data):
        d.data[k] = d.data[k][keep]


def _set(d, field, values):
    d.data[field] = np.asarray(values).astype(d.data[field].dtype)


class Known:
    """The values put into one log."""


def make_log(stem, out):
    from pyulog import ULog
    u = ULog(os.path.join(realdata_dir(), stem + ".ulg"), TOPICS)
    k = Known()
    sc = _topic(u, "sensor_combined")
    n = sc.data["timestamp"].size
    # an exact 250 Hz grid: the only holes are the samples removed here
    _set(sc, "timestamp", sc.data["timestamp"][0] + 4000 * np.arange(n))
    keep = np.arange(n) % 4 != 3        # drop every fourth IMU sample
    keep[-1] = True
    _keep_rows(sc, keep)
    n = sc.data["timestamp"].size
    i = np.arange(n)
    k.gyro = np.stack([0.01 + 1e-4 * i, -0.02 + 0 * i, 0.5 * np.sin(i / 50)], axis=-1).astype(np.float32)
    k.accel = np.stack([0.1 + 0 * i, -0.2 + 0 * i, -G0 + 1e-3 * i], axis=-1).astype(np.float32)
    for a in range(3):
        _set(sc, f"gyro_rad[{a}]", k.gyro[:, a])
        _set(sc, f"accelerometer_m_s2[{a}]", k.accel[:, a])
    float_dt = np.issubdtype(sc.data["gyro_integral_dt"].dtype, np.floating)
    _set(sc, "gyro_integral_dt", np.full(n, 0.004 if float_dt else 4000))
    _set(sc, "accelerometer_integral_dt", np.full(n, 0.004 if float_dt else 4000))
    k.imu_t = sc.data["timestamp"].astype(np.int64)
    k.imu_missing = int(np.count_nonzero(~keep))
    gps = _topic(u, "vehicle_gps_position")
    if gps is not None:
        m = gps.data["timestamp"].size
        j = np.arange(m)
        k.lat = 47.25 + 1e-6 * j
        k.lon = 8.5 - 1e-6 * j
        k.h = 500.0 + 0.1 * j
        k.eph = 0.5 + 0.01 * j
        k.vel_ok = j % 3 != 0
        if "latitude_deg" in gps.data:
            _set(gps, "latitude_deg", k.lat)
            _set(gps, "longitude_deg", k.lon)
            _set(gps, "altitude_ellipsoid_m", k.h)
            _set(gps, "altitude_msl_m", k.h - 47.0)
        else:
            _set(gps, "lat", np.round(k.lat * 1e7))
            _set(gps, "lon", np.round(k.lon * 1e7))
            _set(gps, "alt_ellipsoid", np.round(k.h * 1e3))
            _set(gps, "alt", np.round((k.h - 47.0) * 1e3))
        _set(gps, "eph", k.eph)
        _set(gps, "epv", 2 * k.eph)
        _set(gps, "fix_type", np.where(j % 2 == 0, 6, 3))
        _set(gps, "vel_ned_valid", k.vel_ok)
        _set(gps, "vel_n_m_s", np.full(m, 1.5))
        _set(gps, "s_variance_m_s", np.full(m, 0.3))
        _set(gps, "satellites_used", np.full(m, 12))
        k.gps_t = (gps.data["timestamp_sample"] if "timestamp_sample" in gps.data and np.all(
            gps.data["timestamp_sample"] > 0) else gps.data["timestamp"]).astype(np.int64)
    att = _topic(u, "vehicle_attitude")
    m = att.data["timestamp"].size
    k.yaw = np.linspace(-3.0, 3.0, m)
    k.roll = np.full(m, 0.1)
    # q = yaw about z then roll about x: (cos y/2, 0, 0, sin y/2) (cos r/2, sin r/2, 0, 0)
    cy, sy, cr, sr = np.cos(k.yaw / 2), np.sin(k.yaw / 2), np.cos(k.roll / 2), np.sin(k.roll / 2)
    for a, v in enumerate((cy * cr, cy * sr, sy * sr, sy * cr)):
        _set(att, f"q[{a}]", v)
    u.write_ulog(out)
    return u, k


def run_import(log, stem):
    return subprocess.run([sys.executable, os.path.join(TOOLS, "ulog-import"), log, stem], capture_output=True,
                          text=True)


class UlogRoundTrip(unittest.TestCase):
    def check_log(self, stem, has_gps=True):
        d = scratch("ulog")
        log = os.path.join(d, stem + ".known.ulg")
        _, k = make_log(stem, log)
        p = run_import(log, os.path.join(d, stem))
        self.assertEqual(p.returncode, 0, p.stderr)
        csv = read_sensor_csv(os.path.join(d, stem + ".csv"))
        imu = csv["imu"]
        np.testing.assert_array_equal(imu["time_us"], k.imu_t)
        np.testing.assert_allclose(imu["dt_s"], 0.004, rtol=1e-6)
        for a, ax in enumerate("xyz"):
            np.testing.assert_allclose(imu[f"dtheta_{ax}_rad"], k.gyro[:, a].astype(float) * 0.004, rtol=1e-6,
                                       atol=1e-12)
            np.testing.assert_allclose(imu[f"dv_{ax}_mps"], k.accel[:, a].astype(float) * 0.004, rtol=1e-6)
        # the removed samples are reported, not filled
        self.assertIn(f"about {k.imu_missing} samples missing", p.stderr)
        if has_gps:
            g = csv["gps"]
            np.testing.assert_array_equal(g["time_us"], k.gps_t)
            np.testing.assert_allclose(g["lat_deg"], k.lat, atol=1.5e-7)
            np.testing.assert_allclose(g["lon_deg"], k.lon, atol=1.5e-7)
            np.testing.assert_allclose(g["alt_m"], k.h, atol=2e-3)  # the ellipsoid height, not AMSL
            np.testing.assert_allclose(g["h_acc_m"], k.eph, rtol=1e-6)
            np.testing.assert_allclose(g["v_acc_m"], 2 * k.eph, rtol=1e-6)
            np.testing.assert_array_equal(g["fix_quality"], np.where(np.arange(k.lat.size) % 2 == 0, 4, 1))
            np.testing.assert_array_equal(np.isnan(g["vn_mps"]), ~k.vel_ok)
            np.testing.assert_allclose(g["vn_mps"][k.vel_ok], 1.5)
            np.testing.assert_allclose(g["vel_acc_mps"][k.vel_ok], 0.3, rtol=1e-6)
            np.testing.assert_array_equal(g["satellites"], 12)
        ref, _ = read_reference_csv(os.path.join(d, stem + ".reference.csv"))
        np.testing.assert_allclose(ref["yaw_rad"], k.yaw, atol=1e-6)
        np.testing.assert_allclose(ref["roll_rad"], k.roll, atol=1e-6)
        np.testing.assert_allclose(ref["pitch_rad"], 0.0, atol=1e-6)

    def test_old_gps_units(self):           # lat/lon 1e-7 deg, altitudes mm; integration intervals us
        self.check_log("sample_log_small")

    def test_new_gps_units(self):           # latitude_deg, altitude_ellipsoid_m
        self.check_log("sample_px4_events")

    def test_float_integration_intervals(self):  # an old PX4: gyro_integral_dt in seconds; no GPS
        self.check_log("sample", has_gps=False)

    def test_missing_topics(self):
        from pyulog import ULog
        d = scratch("ulog")
        u = ULog(os.path.join(realdata_dir(), "sample_log_small.ulg"), TOPICS)
        u._data_list = [x for x in u.data_list if x.name != "sensor_combined"]  # pyulog keeps its topics there
        no_imu = os.path.join(d, "no_imu.ulg")
        u.write_ulog(no_imu)
        p = run_import(no_imu, os.path.join(d, "no_imu"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("no IMU: the log has no 'sensor_combined' topic", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "no_imu.csv")))
        u = ULog(os.path.join(realdata_dir(), "sample_log_small.ulg"), TOPICS)
        u._data_list = [x for x in u.data_list if x.name not in ("vehicle_gps_position", "vehicle_magnetometer",
                                                                   "sensor_mag")]
        bare = os.path.join(d, "imu_only.ulg")
        u.write_ulog(bare)
        p = run_import(bare, os.path.join(d, "imu_only"))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("no GPS (neither vehicle_gps_position nor sensor_gps)", p.stderr)
        self.assertIn("no magnetometer (none of vehicle_magnetometer, sensor_mag", p.stderr)
        csv = read_sensor_csv(os.path.join(d, "imu_only.csv"))
        self.assertEqual(csv["gps"]["time_us"].size, 0)
        self.assertGreater(csv["imu"]["time_us"].size, 1000)

    def test_not_a_ulog(self):
        d = scratch("ulog")
        bad = os.path.join(d, "bad.ulg")
        with open(bad, "wb") as f:
            f.write(b"not a ulog file at all" * 10)
        p = run_import(bad, os.path.join(d, "bad"))
        self.assertEqual(p.returncode, 1)
        self.assertIn("cannot read as a ULog", p.stderr)
        self.assertNotIn("Traceback", p.stderr)


if __name__ == "__main__":
    main(needs_realdata=True)
