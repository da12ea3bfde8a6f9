"""The C++ sensor CSV version 2 writer read by the other implementation of the format, the Python
one (tools/heliest_tools/sensor_csv.py, which the importers and heliest-allan use). A raw simulated
capture (heliest-sim --capture-raw) and a synthetic one with every raw message (heliest-can synth
--raw: distinct horizontal and vertical accuracies, velocities, rates) are decoded twice by
heliest-can: as one row per message (--format messages, the codec's values with 17 digits) and as
a sensor CSV version 2 (--format sensor-csv2). Every value the Python reader gets must be the
message's, in the format's units.
usage: test_csv2_cpp_to_python.py HELIEST_SIM HELIEST_CAN SOURCE_DIR SCRATCH_DIR"""
import math
import os
import subprocess
import sys
import unittest

SIM, CAN, SRC, SCRATCH = sys.argv[1:5]
sys.path.insert(0, os.path.join(SRC, "tools"))
from heliest_tools.sensor_csv import read_sensor_csv  # noqa: E402


def messages(path):
    """{message name: [row of floats]} from heliest-can's --format messages."""
    out = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            cells = line.rstrip("\n").split(",")
            out.setdefault(cells[0], []).append([float(c) for c in cells[1:]])
    return out


class CppWriterPythonReader(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        os.makedirs(SCRATCH, exist_ok=True)
        cap = os.path.join(SCRATCH, "raw.log")
        cls.csv = os.path.join(SCRATCH, "raw.csv")
        msg = os.path.join(SCRATCH, "raw.messages.csv")
        subprocess.run([SIM, "--duration", "4", "--seed", "5", "--out", os.devnull, "--capture", cap,
                        "--capture-raw"], check=True, capture_output=True)
        subprocess.run([CAN, "decode", "--log", cap, "--format", "sensor-csv2", "--out", cls.csv], check=True,
                       capture_output=True)
        subprocess.run([CAN, "decode", "--log", cap, "--out", msg], check=True, capture_output=True)
        cls.msgs = messages(msg)
        cls.rows = read_sensor_csv(cls.csv)

    def us(self, seconds):
        return round(seconds * 1e6)

    def test_imu_increments_with_their_intervals(self):
        m, r = self.msgs["ImuIncrement"], self.rows["imu"]
        self.assertEqual(len(r["time_us"]), len(m))
        for i, row in enumerate(m):
            self.assertEqual(r["time_us"][i], self.us(row[0]))
            for k, c in enumerate(["dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad", "dv_x_mps", "dv_y_mps", "dv_z_mps"]):
                self.assertEqual(r[c][i], row[1 + k], c)
        # dt_s: the intervals of the time tags (the simulator's 100 Hz IMU: 10 ms each).
        for dt in r["dt_s"]:
            self.assertAlmostEqual(dt, 0.01, delta=1e-9)

    def test_accelerometer_and_magnetometer_vectors(self):
        for name, kind, cols in [("AccelerometerVector", "accelerometer", ["accel_x_mps2", "accel_y_mps2", "accel_z_mps2"]),
                                 ("MagnetometerVector", "magnetometer", ["mag_x_gauss", "mag_y_gauss", "mag_z_gauss"])]:
            m, r = self.msgs[name], self.rows[kind]
            self.assertGreater(len(m), 30, name)
            self.assertEqual(len(r["time_us"]), len(m), name)
            for i, row in enumerate(m):
                self.assertEqual(r["time_us"][i], self.us(row[0]))
                for k, c in enumerate(cols):
                    self.assertEqual(r[c][i], row[1 + k], c)

    def test_gps_in_degrees_with_its_accuracy_and_no_velocity(self):
        fixes, acc, r = self.msgs["GpsFix"], self.msgs["GpsAccuracy"], self.rows["gps"]
        self.assertEqual(len(r["time_us"]), len(fixes))
        self.assertEqual(len(acc), len(fixes))
        for i, (fix, a) in enumerate(zip(fixes, acc)):
            self.assertEqual(r["time_us"][i], self.us(fix[0]))
            self.assertAlmostEqual(r["lat_deg"][i], math.degrees(fix[1]), delta=1e-12)
            self.assertAlmostEqual(r["lon_deg"][i], math.degrees(fix[2]), delta=1e-12)
            self.assertEqual(r["alt_m"][i], fix[3])
            self.assertEqual(r["fix_quality"][i], fix[4])
            self.assertEqual(r["satellites"][i], fix[5])
            self.assertEqual(r["h_acc_m"][i], a[1])
            self.assertEqual(r["v_acc_m"][i], a[2])
            for c in ("vn_mps", "ve_mps", "vd_mps", "vel_acc_mps"):  # the capture has no 4006: empty
                self.assertTrue(math.isnan(r[c][i]), c)

    def test_no_angle_rows_in_a_raw_capture(self):
        self.assertEqual(len(self.rows["compass"]["time_us"]), 0)
        self.assertEqual(len(self.rows["inclinometers"]["time_us"]), 0)


class CppWriterPythonReaderEveryRawMessage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        os.makedirs(SCRATCH, exist_ok=True)
        cap = os.path.join(SCRATCH, "synth-raw.log")
        csv = os.path.join(SCRATCH, "synth-raw.csv")
        msg = os.path.join(SCRATCH, "synth-raw.messages.csv")
        subprocess.run([CAN, "synth", "--seconds", "3", "--raw", "--out", cap], check=True, capture_output=True)
        subprocess.run([CAN, "decode", "--log", cap, "--format", "sensor-csv2", "--out", csv], check=True,
                       capture_output=True)
        subprocess.run([CAN, "decode", "--log", cap, "--out", msg], check=True, capture_output=True)
        cls.msgs = messages(msg)
        cls.rows = read_sensor_csv(csv)

    def test_rates(self):
        m, r = self.msgs["ImuRate"], self.rows["imu_rate"]
        self.assertEqual(len(m), 300)
        self.assertEqual(len(r["time_us"]), 300)
        cols = ["gyro_x_radps", "gyro_y_radps", "gyro_z_radps", "accel_x_mps2", "accel_y_mps2", "accel_z_mps2"]
        for i, row in enumerate(m):
            self.assertEqual(r["time_us"][i], round(row[0] * 1e6))
            for k, c in enumerate(cols):
                self.assertEqual(r[c][i], row[1 + k], c)

    def test_angles_kept(self):
        for name, kind, cols in [("CompassYaw", "compass", ["yaw_rad"]),
                                 ("Inclinometers", "inclinometers", ["roll_rad", "pitch_rad"])]:
            m, r = self.msgs[name], self.rows[kind]
            self.assertEqual(len(r["time_us"]), len(m))
            for i, row in enumerate(m):
                for k, c in enumerate(cols):
                    self.assertEqual(r[c][i], row[1 + k], c)

    def test_gps_accuracy_and_velocity_in_the_fixs_row(self):
        fixes, acc, vel, r = self.msgs["GpsFix"], self.msgs["GpsAccuracy"], self.msgs["GpsVelocity"], self.rows["gps"]
        self.assertEqual(len(fixes), 15)
        self.assertEqual(len(r["time_us"]), 15)
        for i in range(15):
            self.assertEqual(acc[i][0], fixes[i][0])  # the fix's time tag
            self.assertEqual(r["h_acc_m"][i], acc[i][1])
            self.assertEqual(r["v_acc_m"][i], acc[i][2])
            # Horizontal and vertical, not swapped (within F@15's resolution, 2^-16 m).
            self.assertAlmostEqual(r["h_acc_m"][i], 0.5, delta=2 ** -16)
            self.assertAlmostEqual(r["v_acc_m"][i], 0.8, delta=2 ** -16)
            for k, c in enumerate(["vn_mps", "ve_mps", "vd_mps", "vel_acc_mps"]):
                self.assertEqual(r[c][i], vel[i][1 + k], c)
            self.assertAlmostEqual(r["vel_acc_mps"][i], 0.15, delta=2 ** -21)  # F@10


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
