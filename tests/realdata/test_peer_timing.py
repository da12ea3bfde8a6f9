"""tools/heliest_tools/peer_timing.py (tools/make-performance's table of the peers) on a short hover:
its command line prints JSON that parses, with every peer timed on every sample, and each peer's
estimate of the hover's attitude is near the truth, so a script that ran no filter, or one fed the
wrong frames or units, fails. No time is asserted (a figure only has to be positive and finite).
Skips (77) when the virtual environment lacks vqf, ahrs or imufusion, except under CI (the
environment variable CI set), where their absence fails."""
import importlib.util
import json
import math
import os
import subprocess
import sys
import unittest

import common
from heliest_tools import peer_timing

# Bounds (deg) on each peer's largest error over the last quarter of 10 s of the noisy hover: its
# estimates are a few hundredths of a degree from the truth in tilt, a tenth in heading; a frame or
# unit error is tens of degrees.
BOUND_DEG = 1.0


class PeerTiming(unittest.TestCase):
    def test_the_command_line_prints_every_peer_near_the_truth(self):
        env = dict(os.environ, PYTHONPATH=common.TOOLS)
        r = subprocess.run([sys.executable, "-m", "heliest_tools.peer_timing", "--seconds", "10", "--runs", "2"],
                           capture_output=True, text=True, env=env, check=True)
        out = json.loads(r.stdout)
        self.assertEqual(out["samples"], 1000)
        self.assertEqual(out["runs"], 2)
        self.assertEqual([p["name"] for p in out["peers"]], [p[0] for p in peer_timing.PEERS])
        for p in out["peers"]:
            for key in ("cpu_ns_per_sample", "wall_ns_per_sample"):
                self.assertTrue(math.isfinite(p[key]) and p[key] > 0, f"{p['name']} {key}")
            self.assertLess(p["error_deg"][p["checked"]], BOUND_DEG, p["name"])
            self.assertLess(p["error_deg"]["inclination"], BOUND_DEG, p["name"])
        self.assertEqual(set(out["versions"]), {"vqf", "ahrs", "imufusion"})

    def test_the_hover_is_what_the_benchmarks_fly(self):
        imu, mag, q_true = peer_timing.hover(2.0)
        self.assertEqual(len(imu["time_us"]), 200)
        self.assertEqual(len(mag["time_us"]), 20)  # 10 Hz
        self.assertEqual(int(mag["time_us"][0]), 100_000)
        self.assertAlmostEqual(float(imu["gyr"][:, 2].mean()), peer_timing.YAW_RATE, delta=0.001)
        # The field in the body at the last magnetometer sample, turned back by the true yaw: north and down.
        psi = peer_timing.YAW_RATE * 2.0
        m = mag["mag"][-1]
        north = math.cos(psi) * m[0] - math.sin(psi) * m[1]
        self.assertAlmostEqual(north, peer_timing.FIELD_NED[0], delta=0.01)
        self.assertAlmostEqual(float(q_true[-1, 3]), math.sin(psi / 2), places=12)


if __name__ == "__main__":
    if not all(importlib.util.find_spec(m) for m in ("vqf", "ahrs", "imufusion")):
        if os.environ.get("CI"):
            print("failed: under CI the virtual environment must have vqf, ahrs and imufusion (tools/setup test)")
            sys.exit(1)
        print("skipped: the virtual environment lacks vqf, ahrs or imufusion (tools/setup test installs them)")
        sys.exit(common.SKIP)
    common.main()
