"""The test bed end to end (heliest-testbed, heliest-run, VQF, Madgwick, Fusion; label testbed):
each peer on noise-free samples of a body at rest returns the truth (so the frame conversions of
tools/heliest_tools/testbed.py are right: the truth is the oracle), and one short trial (the magnet
class, 4 s of motion) runs through the whole comparison and gives finite metrics for every filter. Skips (77) when
the virtual environment lacks vqf, ahrs or imufusion.

usage: test_testbed_peers.py HELIEST_TESTBED HELIEST_RUN"""
import importlib.util
import math
import os
import subprocess
import sys
import unittest

import numpy as np

import common
from heliest_tools import testbed

ARGS = sys.argv[1:3]
del sys.argv[1:3]


def generate(out, classes, motion, ideal=False):
    cmd = [ARGS[0], "--out-dir", out, "--class", ",".join(classes), "--motion", str(motion), "--seed", "2"]
    subprocess.run(cmd + (["--ideal"] if ideal else []), check=True, capture_output=True)


class PeersAtRest(unittest.TestCase):
    def test_each_peer_returns_the_resting_truth(self):
        out = common.scratch("testbed-rest")
        generate(out, ["rest"], 5, ideal=True)
        truth = testbed.read_truth(os.path.join(out, "rest.truth.csv"))
        imu, mag = testbed.read_trial(os.path.join(out, "rest.csv"))
        decl = testbed.declination_from_config(os.path.join(common.SOURCE, "configs", "testbed.toml"))
        late = truth["time_us"] > truth["time_us"][-1] - 2_000_000  # the last 2 s: every filter has settled
        for name, q in (("VQF", testbed.run_vqf(imu, mag, decl)), ("Fusion", testbed.run_fusion(imu, mag, decl)),
                        ("Madgwick", testbed.run_madgwick(imu, mag, decl, 0.1))):
            total = np.degrees(testbed.error_angles(q[late], truth["q"][late])[0])
            self.assertLess(float(np.max(total)), 0.5, name)


class RealDataPeers(unittest.TestCase):
    def test_the_real_logs_peer_comparison_measures_what_the_test_bed_does(self):
        # real_data.peers_agreement (Euler angles, time matching, rotation_angle) against the test
        # bed's own metric (testbed.error_angles on the quaternions) for the same runs, with the
        # truth as the reference: two paths to one number.
        from heliest_tools import frames, real_data

        out = common.scratch("testbed-realdata-peers")
        generate(out, ["slow_rotation"], 4)
        truth = testbed.read_truth(os.path.join(out, "slow_rotation.truth.csv"))
        csv = os.path.join(out, "slow_rotation.csv")
        imu, mag = testbed.read_trial(csv)
        decl = testbed.declination_from_config(os.path.join(common.SOURCE, "configs", "testbed.toml"))
        roll, pitch, yaw = frames.euler_zyx(truth["q"])
        nan = np.full(len(roll), np.nan)
        ref = {"time_us": truth["time_us"], "roll_rad": roll, "pitch_rad": pitch, "yaw_rad": yaw,
               "north_m": nan, "east_m": nan, "down_m": nan}
        t_from = float(truth["time_us"][0]) * 1e-6 + 2.0
        got = real_data.peers_agreement(csv, ref, decl, t_from)
        self.assertEqual(set(got), set(real_data.PEERS))
        late = truth["time_us"] * 1e-6 >= t_from
        runs = {"VQF": testbed.run_vqf(imu, mag, decl), "Fusion": testbed.run_fusion(imu, mag, decl),
                "Madgwick": testbed.run_madgwick(imu, mag, decl, real_data.PEER_MADGWICK_GAIN)}
        for name, q in runs.items():
            total = np.degrees(testbed.error_angles(q[late], truth["q"][late])[0])
            expect = float(np.sqrt(np.mean(total ** 2)))
            self.assertEqual(got[name]["attitude_samples"], int(late.sum()), name)
            self.assertAlmostEqual(got[name]["attitude_deg"]["rms"], expect, delta=1e-6 + 1e-6 * expect, msg=name)


class ShortComparison(unittest.TestCase):
    def test_one_short_trial_gives_finite_metrics_for_every_filter(self):
        out = common.scratch("testbed-short")
        section = os.path.join(out, "section.json")
        rc = testbed.main(["--testbed", ARGS[0], "--heliest-run", ARGS[1], "--out", out, "--motion", "4",
                           "--classes", "magnet", "--figure-class", "magnet", "--section", section])
        self.assertEqual(rc, 0)
        import json

        r = json.load(open(os.path.join(out, "results.json")))
        self.assertEqual(set(r["rows"]), {"magnet"})
        self.assertIn(r["madgwick_gain"], [str(g) for g in testbed.MADGWICK_GAINS] + list(testbed.MADGWICK_GAINS))
        for c, row in r["rows"].items():
            for f in testbed.FILTERS:
                for m in ("total", "heading", "inclination"):
                    self.assertTrue(math.isfinite(row[f][m]), f"{c} {f} {m}")
                self.assertLessEqual(row[f]["inclination"], row[f]["total"] + 1e-9)
        s = json.load(open(section))
        self.assertTrue(os.path.exists(os.path.join(out, s["figures"][0]["file"])))


if __name__ == "__main__":
    if not all(importlib.util.find_spec(m) for m in ("vqf", "ahrs", "imufusion")):
        print("skipped: the virtual environment lacks vqf, ahrs or imufusion (tools/setup test installs them)")
        sys.exit(common.SKIP)
    common.main()
