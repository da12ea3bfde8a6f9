"""tools/ros2bag-import on a ROS 2 bag written here with rosbags' own writer (no public bag in the
project): known IMU, magnetometer, GPS fix (with covariance) and velocity messages in ROS's axes
(body FLU, world ENU, tesla), a dropped IMU stretch; every value read back in heliest's axes and
units (body FRD, NED, gauss), checked against the conversions worked out by hand below."""
import math
import os
import shutil
import subprocess
import sys
import unittest

import numpy as np

from common import TOOLS, main, scratch
from heliest_tools.sensor_csv import read_reference_csv, read_sensor_csv

RATE = 200  # Hz
N = 400     # 2 s
DROPPED = range(100, 110)  # ten IMU messages missing: one gap
YAW_ENU = math.radians(30.0)  # nose 30 deg north of east: NED yaw 60 deg


def write_bag(path):
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_HUMBLE)
    T = ts.types
    Header, Time = T["std_msgs/msg/Header"], T["builtin_interfaces/msg/Time"]
    V3, Q = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Quaternion"]
    Imu, Mag = T["sensor_msgs/msg/Imu"], T["sensor_msgs/msg/MagneticField"]
    Fix, Status = T["sensor_msgs/msg/NavSatFix"], T["sensor_msgs/msg/NavSatStatus"]
    Twist, TwistStamped = T["geometry_msgs/msg/Twist"], T["geometry_msgs/msg/TwistStamped"]
    t0 = 1_700_000_000 * 10**9  # Unix time, ns

    def header(k_ns):
        return Header(stamp=Time(sec=k_ns // 10**9, nanosec=k_ns % 10**9), frame_id="base_link")

    cov9 = np.zeros(9)
    with Writer(path, version=8) as w:
        ci = w.add_connection("/imu/data", Imu.__msgtype__, typestore=ts)
        cm = w.add_connection("/imu/mag", Mag.__msgtype__, typestore=ts)
        cf = w.add_connection("/fix", Fix.__msgtype__, typestore=ts)
        cv = w.add_connection("/fix_velocity", TwistStamped.__msgtype__, typestore=ts)
        for k in range(N):
            tk = t0 + k * 10**9 // RATE
            if k not in DROPPED:
                msg = Imu(header=header(tk),
                          orientation=Q(x=0.0, y=0.0, z=math.sin(YAW_ENU / 2), w=math.cos(YAW_ENU / 2)),
                          orientation_covariance=cov9,
                          angular_velocity=V3(x=0.01 * k, y=0.2, z=-0.3), angular_velocity_covariance=cov9,
                          linear_acceleration=V3(x=0.5, y=-0.25, z=9.80665), linear_acceleration_covariance=cov9)
                w.write(ci, tk + 3_000_000, ts.serialize_cdr(msg, Imu.__msgtype__))  # received 3 ms later
            if k % 4 == 0:  # 50 Hz
                msg = Mag(header=header(tk), magnetic_field=V3(x=2e-5, y=-1e-6 * k, z=-4.4e-5),
                          magnetic_field_covariance=cov9)
                w.write(cm, tk, ts.serialize_cdr(msg, Mag.__msgtype__))
            if k % 40 == 0:  # 5 Hz
                j = k // 40
                cov = np.array([4.0, 0, 0, 0, 1.0, 0, 0, 0, 9.0])  # var east 4, north 1, up 9 m^2
                msg = Fix(header=header(tk), status=Status(status=2 if j % 2 else 0, service=1),
                          latitude=47.25 + 1e-6 * j, longitude=8.5, altitude=500.0 + j,
                          position_covariance=cov, position_covariance_type=2 if j != 3 else 0)
                w.write(cf, tk, ts.serialize_cdr(msg, Fix.__msgtype__))
                tw = TwistStamped(header=header(tk + 1_000_000),
                                  twist=Twist(linear=V3(x=1.0, y=2.0, z=0.5), angular=V3(x=0.0, y=0.0, z=0.0)))
                w.write(cv, tk + 1_000_000, ts.serialize_cdr(tw, TwistStamped.__msgtype__))
    return t0 // 1000


def run_tool(*args):
    return subprocess.run([sys.executable, os.path.join(TOOLS, "ros2bag-import"), *args], capture_output=True,
                          text=True)


class Ros2BagRoundTrip(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = scratch("ros2")
        cls.bag = os.path.join(cls.dir, "known_bag")
        shutil.rmtree(cls.bag, ignore_errors=True)
        cls.t0 = write_bag(cls.bag)
        cls.stem = os.path.join(cls.dir, "known")
        cls.p = run_tool(cls.bag, cls.stem, "--vel-acc-mps", "0.2")

    def test_imports(self):
        self.assertEqual(self.p.returncode, 0, self.p.stderr)
        # the ten dropped messages: one gap, reported
        self.assertIn("/imu/data: 1 gap(s)", self.p.stderr)
        self.assertIn("about 10 samples missing", self.p.stderr)

    def test_imu_in_body_frd(self):
        imu = read_sensor_csv(self.stem + ".csv")["imu_rate"]
        k = np.array([k for k in range(N) if k not in DROPPED])
        np.testing.assert_array_equal(imu["time_us"], self.t0 + k * 5000)  # header stamps, not arrival
        np.testing.assert_allclose(imu["gyro_x_radps"], 0.01 * k)
        np.testing.assert_allclose(imu["gyro_y_radps"], -0.2)   # FLU y (left) -> FRD y (right)
        np.testing.assert_allclose(imu["gyro_z_radps"], 0.3)    # FLU z (up) -> FRD z (down)
        np.testing.assert_allclose(imu["accel_z_mps2"], -9.80665)  # at rest: (0, 0, -g) in FRD
        np.testing.assert_allclose(imu["accel_y_mps2"], 0.25)

    def test_magnetometer_in_gauss(self):
        m = read_sensor_csv(self.stem + ".csv")["magnetometer"]
        k = np.arange(0, N, 4)
        np.testing.assert_allclose(m["mag_x_gauss"], 0.2)        # 2e-5 T = 0.2 gauss
        np.testing.assert_allclose(m["mag_y_gauss"], 1e-2 * k)   # -(-1e-6 k T)
        np.testing.assert_allclose(m["mag_z_gauss"], 0.44)

    def test_gps_accuracy_and_velocity(self):
        g = read_sensor_csv(self.stem + ".csv")["gps"]
        j = np.arange(N // 40)
        np.testing.assert_allclose(g["lat_deg"], 47.25 + 1e-6 * j)
        np.testing.assert_allclose(g["alt_m"], 500.0 + j)
        # per-axis horizontal sigma sqrt((1 + 4) / 2), vertical sqrt(9); unknown covariance: empty
        h = np.where(j == 3, np.nan, math.sqrt(2.5))
        np.testing.assert_allclose(g["h_acc_m"], h, equal_nan=True)
        np.testing.assert_allclose(g["v_acc_m"], np.where(j == 3, np.nan, 3.0), equal_nan=True)
        np.testing.assert_array_equal(g["fix_quality"], np.where(j % 2, 2, 1))
        # ENU (1, 2, 0.5) -> NED (2, 1, -0.5); paired with the fix 1 ms apart
        np.testing.assert_allclose(g["vn_mps"], 2.0)
        np.testing.assert_allclose(g["ve_mps"], 1.0)
        np.testing.assert_allclose(g["vd_mps"], -0.5)
        np.testing.assert_allclose(g["vel_acc_mps"], 0.2)

    def test_orientation_as_reference(self):
        ref, meta = read_reference_csv(self.stem + ".reference.csv")
        self.assertEqual(meta["source"], "ros2-imu-orientation")
        np.testing.assert_allclose(np.degrees(ref["yaw_rad"]), 60.0, atol=1e-9)
        np.testing.assert_allclose(ref["roll_rad"], 0.0, atol=1e-12)

    def test_no_accuracy_no_velocity_and_bad_input(self):
        p = run_tool(self.bag, os.path.join(self.dir, "noacc"))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("carries no accuracy: velocities not written", p.stderr)
        self.assertTrue(np.all(np.isnan(read_sensor_csv(os.path.join(self.dir, "noacc.csv"))["gps"]["vn_mps"])))
        notbag = os.path.join(self.dir, "not_a_bag")
        os.makedirs(notbag, exist_ok=True)
        p = run_tool(notbag, os.path.join(self.dir, "x"))
        self.assertEqual(p.returncode, 1)
        self.assertIn("cannot read as a ROS 2 bag", p.stderr)
        self.assertNotIn("Traceback", p.stderr)


if __name__ == "__main__":
    main()
