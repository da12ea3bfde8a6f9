"""The tools' own building blocks against hand-derived values: the sensor CSV version 2 round trip
and its error messages, the axis and unit conversions, the hole counts of known time stamps."""
import math
import os
import unittest

import numpy as np

from common import main, scratch
from heliest_tools import frames
from heliest_tools.holes import topic_summary
from heliest_tools.sensor_csv import FormatError, read_sensor_csv, write_sensor_csv


class SensorCsv(unittest.TestCase):
    def test_round_trip_of_every_kind(self):
        rng = np.random.default_rng(4)
        path = os.path.join(scratch("formats"), "all.csv")
        t_imu = 1_700_000_000_000_000 + np.arange(5) * 4000  # Unix-time microseconds: beyond 2^50
        imu = {"dt_s": np.full(5, 0.004), **{f"dtheta_{a}_rad": rng.normal(size=5) for a in "xyz"},
               **{f"dv_{a}_mps": rng.normal(size=5) for a in "xyz"}}
        gps = {"lat_deg": np.array([47.3977422, 63.4170622]), "lon_deg": np.array([8.5455939, 10.4082151]),
               "alt_m": np.array([488.0, 106.766]), "h_acc_m": np.array([0.44, np.nan]),
               "v_acc_m": np.array([0.54, np.nan]), "vn_mps": np.array([0.1, np.nan]),
               "ve_mps": np.array([-0.2, np.nan]), "vd_mps": np.array([0.0, np.nan]),
               "vel_acc_mps": np.array([0.25, np.nan]), "fix_quality": np.array([1, 4]),
               "satellites": np.array([10, 16])}
        mag = {f"mag_{a}_gauss": rng.normal(size=3) for a in "xyz"}
        n = write_sensor_csv(path, [("imu", t_imu, imu), ("gps", t_imu[[1, 3]] + 1, gps),
                                    ("magnetometer", t_imu[:3] + 2, mag)], ["a comment"], (47.0, 8.0, 400.0))
        self.assertEqual(n, 10)
        with open(path) as f:
            lines = f.read().splitlines()
        self.assertEqual(lines[0], "# heliest-sensor-csv 2")
        self.assertIn("# origin 47.000000000 8.000000000 400.0000", lines)
        times = [int(x.split(",")[0]) for x in lines if not x.startswith(("#", "time_us"))]
        self.assertEqual(times, sorted(times))
        d = read_sensor_csv(path)
        np.testing.assert_array_equal(d["imu"]["time_us"], t_imu)
        for c, v in imu.items():
            np.testing.assert_allclose(d["imu"][c], v, rtol=1e-9)
        for c, v in gps.items():
            np.testing.assert_allclose(d["gps"][c], v, rtol=1e-9, equal_nan=True)
        for c, v in mag.items():
            np.testing.assert_allclose(d["magnetometer"][c], v, rtol=1e-9)
        self.assertEqual(d["compass"]["time_us"].size, 0)

    def check_error(self, text, message):
        path = os.path.join(scratch("formats"), "bad.csv")
        with open(path, "w") as f:
            f.write(text)
        with self.assertRaises(FormatError) as e:
            read_sensor_csv(path)
        self.assertIn(message, str(e.exception))

    def test_errors_name_file_line_and_column(self):
        head = "# heliest-sensor-csv 2\ntime_us,kind,mag_x_gauss,mag_y_gauss,mag_z_gauss\n"
        self.check_error("# heliest-sensor-csv 3\n", "bad.csv:1: not a heliest sensor CSV version 2")
        self.check_error(head + "10,magnetometer,0.1,0.2,nan\n", "bad.csv:3: column 'mag_z_gauss': not finite")
        self.check_error(head + "10,magnetometer,0.1,,0.3\n", "bad.csv:3: column 'mag_y_gauss': empty")
        self.check_error(head + "# c\n10,magnetometr,0.1,0.2,0.3\n", "bad.csv:4: column 'kind': unknown kind")
        self.check_error(head + "1.5,magnetometer,0.1,0.2,0.3\n", "bad.csv:3: column 'time_us': not a number")
        self.check_error(head + "10,magnetometer,0.1,0.2\n", "bad.csv:3: 4 fields, the header has 5")
        self.check_error(head + "10,gps,0.1,0.2,0.3\n", "a 'gps' row, but the header lacks")
        self.check_error(head + "20,magnetometer,1,1,1\n10,magnetometer,1,1,1\n", "not time-ordered")


class Frames(unittest.TestCase):
    def test_px4_units(self):
        np.testing.assert_allclose(frames.px4_integral_dt_s(np.array([4000, 4888], dtype=np.uint32)), [0.004, 0.004888])
        np.testing.assert_allclose(frames.px4_integral_dt_s(np.array([0.004], dtype=np.float32)), [0.004], rtol=1e-6)
        old = {"lat": np.array([473977420]), "lon": np.array([85455940]), "alt": np.array([488006]),
               "alt_ellipsoid": np.array([535000])}
        lat, lon, h, msl = frames.px4_gps_position(old)
        self.assertAlmostEqual(lat[0], 47.397742)
        self.assertAlmostEqual(lon[0], 8.545594)
        self.assertAlmostEqual(h[0], 535.0)
        self.assertAlmostEqual(msl[0], 488.006)
        new = {"latitude_deg": np.array([47.5]), "longitude_deg": np.array([8.25]),
               "altitude_ellipsoid_m": np.array([500.5]), "altitude_msl_m": np.array([450.0])}
        self.assertEqual([x[0] for x in frames.px4_gps_position(new)], [47.5, 8.25, 500.5, 450.0])
        np.testing.assert_array_equal(frames.px4_fix_quality([0, 1, 2, 3, 4, 5, 6, 8]), [0, 0, 1, 1, 2, 5, 4, 0])

    def test_ros_axes(self):
        np.testing.assert_array_equal(frames.flu_to_frd([1.0, 2.0, 3.0]), [1.0, -2.0, -3.0])
        np.testing.assert_array_equal(frames.enu_to_ned([1.0, 2.0, 3.0]), [2.0, 1.0, -3.0])
        # A ROS vehicle at identity (nose east, body left = north, up) is an NED vehicle with yaw
        # 90 deg: nose east. Its FRD body x (nose) maps to NED east.
        q = frames.ros_quat_to_ned_frd(np.array([1.0, 0.0, 0.0, 0.0]))
        np.testing.assert_allclose(frames.quat_rotate(q, [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0], atol=1e-12)
        np.testing.assert_allclose(frames.quat_rotate(q, [0.0, 0.0, 1.0]), [0.0, 0.0, 1.0], atol=1e-12)
        roll, pitch, yaw = frames.euler_zyx(q)
        self.assertAlmostEqual(float(yaw), math.pi / 2)
        # ENU yaw of +30 deg (nose 30 deg north of east) is NED yaw 60 deg
        c, s = math.cos(math.radians(15)), math.sin(math.radians(15))
        _, _, yaw = frames.euler_zyx(frames.ros_quat_to_ned_frd(np.array([c, 0.0, 0.0, s])))
        self.assertAlmostEqual(math.degrees(float(yaw)), 60.0)

    def test_geodesy(self):
        # WGS-84 at 47.4 deg: 1 - e^2 sin^2 = 0.996376; meridian radius a (1 - e^2) / 0.996376^1.5
        # = 6.37003e6 m, so 1e-5 deg of latitude is 1.11177 m; prime vertical radius
        # a / 0.996376^0.5 = 6.38967e6 m times cos 47.4 deg = 4.32496e6 m: 1e-5 deg of longitude is 0.75486 m.
        o = (47.4, 8.5, 500.0)
        ned = frames.geodetic_to_ned(np.array([47.40001, 47.4]), np.array([8.5, 8.50001]), np.array([500.0, 510.0]), o)
        self.assertAlmostEqual(ned[0, 0], 1.11177, places=3)
        self.assertAlmostEqual(ned[1, 1], 0.75486, places=3)
        self.assertAlmostEqual(ned[1, 2], -10.0, places=4)


class Holes(unittest.TestCase):
    def test_counts_drops_and_gaps(self):
        t = np.arange(0, 1000) * 4000  # 250 Hz
        keep = np.ones(t.size, dtype=bool)
        keep[[100, 200, 201]] = False     # one drop and a double drop: 3 missing, no gap (< 3 periods)
        keep[500:510] = False             # a gap of 11 periods: 10 missing
        s = topic_summary("x", t[keep])
        self.assertAlmostEqual(s["rate_hz"], 250.0)
        self.assertEqual(s["missing_est"], 13)
        self.assertEqual(s["gaps"], 1)
        self.assertAlmostEqual(s["longest_gap_s"], 0.044)


if __name__ == "__main__":
    main()
