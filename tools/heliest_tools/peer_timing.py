"""The peers' time per IMU sample on issue 15's workload (tools/make-performance's second table).

The workload is bench_attitude's Workload and bench_estimator's kMix flight: a level hover turning at
0.05 rad/s about the vertical, 100 Hz gyro and accelerometer samples (body FRD: the rate (0, 0, 0.05)
rad/s, the specific force (0, 0, -g0)) and a 10 Hz magnetometer (a field of 0.2 gauss north and 0.43
gauss down, turned into the body by the yaw), with a little seeded white noise (gyro 0.002 rad/s,
accelerometer 0.05 m/s^2, magnetometer 0.002 gauss per sample): exact samples would hold Fusion at
its start, upside down (its accelerometer feedback is a cross product, zero for exactly opposite
vectors; VQF leaves the same identity start on exact samples too). Each peer runs over the whole record (60 s,
6000 samples by default), fresh, several times; the figure is the median over the runs of the CPU
time (and of the wall time) of the peer's call, divided by the number of IMU samples.

What each peer is given and how it is called:
  VQF 9D (vqf.VQF, defaults): updateBatch, one call for the record (VQF's C++ loop), the
    magnetometer as an array at the IMU rate whose rows between the 10 Hz samples are zero (VQF
    skips a [0 0 0] sample), magTs 0.1 s;
  VQF 6D: the same without the magnetometer;
  BasicVQF 9D (vqf.BasicVQF, defaults): updateBatch as VQF 9D;
  VQF 9D, Python loop: tools/heliest_tools/testbed.py's run_vqf (updateGyr, updateAcc, updateMag at
    10 Hz and getQuat9D per sample from Python): the interpreter's share of a per-sample loop;
  Fusion (imufusion.Ahrs, defaults but the sample rate): testbed.py's run_fusion, a Python loop of
    one update per sample with the latest magnetometer sample held (imufusion has no batch call), so
    its figure is an upper bound on Fusion's C, most of it the interpreter;
  Fusion (C), with --fusion-c PROGRAM (tools/results/fusion_timing.c, built by tools/make-performance
    against the C sources of imufusion's source distribution): the same samples, held magnetometer
    and settings, FusionAhrsUpdate and FusionAhrsGetQuaternion per sample in a C loop (zero field
    rows before the first magnetometer sample, which Fusion's update skips, where run_fusion calls
    update_no_magnetometer).
The two testbed.py callers also turn the estimates to body-to-NED (vectorised, after the loop): that
conversion's own time per sample is printed as "conversion_ns_per_sample" (a small part of theirs).
Each peer's estimates are checked against the hover's truth over the last quarter of the record
(total error for the 9D filters and Fusion, inclination for VQF 6D): "error_deg".

  python -m heliest_tools.peer_timing [--seconds S] [--runs N] [--fusion-c PROGRAM] [--out FILE.json]
"""
import argparse
import datetime
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from heliest_tools import testbed
from heliest_tools.frames import Q_NED_FROM_ENU, quat_normalise

YAW_RATE = 0.05  # rad/s (tests/bench: kHoverYawRate, kYawRate)
DT = 0.01  # s
MAG_EVERY = 10  # IMU samples per magnetometer sample: 10 Hz
FIELD_NED = np.array([0.2, 0.0, 0.43])  # gauss
NOISE = {"gyr": 0.002, "acc": 0.05, "mag": 0.002}  # standard deviations per sample: rad/s, m/s^2, gauss


def hover(seconds, seed=1):
    """(imu, mag, q_true): testbed.py's dicts for samples k = 1..N at t = k DT, and the body-to-NED
    truth after each IMU sample."""
    rng = np.random.default_rng(seed)
    n = int(round(seconds / DT))
    k = np.arange(1, n + 1)
    t_us = k * int(DT * 1e6)
    psi = YAW_RATE * k * DT
    imu = {"time_us": t_us, "dt": np.full(n, DT),
           "gyr": np.tile([0.0, 0.0, YAW_RATE], (n, 1)) + rng.normal(0.0, NOISE["gyr"], (n, 3)),
           "acc": np.tile([0.0, 0.0, -testbed.G0], (n, 1)) + rng.normal(0.0, NOISE["acc"], (n, 3))}
    m = k % MAG_EVERY == 0
    c, s = np.cos(psi[m]), np.sin(psi[m])
    mag_body = np.stack([c * FIELD_NED[0] + s * FIELD_NED[1], -s * FIELD_NED[0] + c * FIELD_NED[1],
                         np.full(len(c), FIELD_NED[2])], axis=1) + rng.normal(0.0, NOISE["mag"], (len(c), 3))
    q_true = np.stack([np.cos(psi / 2), np.zeros(n), np.zeros(n), np.sin(psi / 2)], axis=1)
    return imu, {"time_us": t_us[m], "mag": mag_body}, q_true


def vqf_batch(imu, mag, cls_name, nine):
    """A callable running one fresh VQF (or BasicVQF) over the record with updateBatch, returning
    its body-to-NED estimates."""
    import vqf

    cls = getattr(vqf, cls_name)
    gyr = np.ascontiguousarray(imu["gyr"], dtype=np.float64)
    acc = np.ascontiguousarray(imu["acc"], dtype=np.float64)
    mag_rows = np.zeros_like(gyr)
    j = testbed.mag_index(imu, mag)
    mag_rows[j >= 0] = mag["mag"][j[j >= 0]]

    def run():
        f = cls(DT, DT, DT * MAG_EVERY)
        out = f.updateBatch(gyr, acc, mag_rows) if nine else f.updateBatch(gyr, acc)
        return out["quat9D" if nine else "quat6D"]

    return run


def fusion_c(program, imu, mag, runs):
    """(CPU ns, wall ns per sample, body-to-NWU quaternions) of fusion_timing.c's PROGRAM on the
    record: Fusion's units (deg/s, g), the latest magnetometer sample held, zero before the first."""
    j = testbed.held_mag_index(imu, mag)
    held = np.zeros_like(imu["gyr"])
    held[j >= 0] = mag["mag"][j[j >= 0]]
    rec = np.hstack([np.degrees(imu["gyr"]), imu["acc"] / testbed.G0, held]).astype(np.float32)
    with tempfile.TemporaryDirectory() as d:
        rec_path, q_path = os.path.join(d, "record.f32"), os.path.join(d, "quaternions.f64")
        rec.tofile(rec_path)
        r = subprocess.run([program, rec_path, q_path, str(runs), repr(1.0 / DT)], capture_output=True, text=True,
                           check=True)
        out = json.loads(r.stdout)
        q = np.fromfile(q_path, dtype=np.float64).reshape(-1, 4)
    if out["samples"] != len(rec) or len(q) != len(rec):
        raise RuntimeError(f"{program}: {out['samples']} samples timed, {len(q)} estimates, of {len(rec)}")
    return out["cpu_ns_per_sample"], out["wall_ns_per_sample"], quat_normalise(q)


def measure(call, runs):
    """(median CPU ns, median wall ns, last result) of call() over runs runs, after one warm-up."""
    result = call()
    cpu, wall = [], []
    for _ in range(runs):
        c0, w0 = time.process_time_ns(), time.perf_counter_ns()
        result = call()
        cpu.append(time.process_time_ns() - c0)
        wall.append(time.perf_counter_ns() - w0)
    return statistics.median(cpu), statistics.median(wall), result


def late_errors(q_ned, q_true):
    """Largest total and inclination error (deg) over the last quarter of the record."""
    late = slice(3 * len(q_true) // 4, None)
    total, _, incl = testbed.error_angles(q_ned[late], q_true[late])
    return {"total": float(np.degrees(np.max(total))), "inclination": float(np.degrees(np.max(incl)))}


PEERS = (
    ("VQF 9D", "vqf.VQF(0.01, 0.01, 0.1).updateBatch(gyr, acc, mag), one call",
     "gyro and accelerometer at 100 Hz, magnetometer at 10 Hz (zero rows between)", "total"),
    ("VQF 6D", "vqf.VQF(0.01, 0.01, 0.1).updateBatch(gyr, acc), one call",
     "gyro and accelerometer at 100 Hz, no magnetometer", "inclination"),
    ("BasicVQF 9D", "vqf.BasicVQF(0.01, 0.01, 0.1).updateBatch(gyr, acc, mag), one call",
     "gyro and accelerometer at 100 Hz, magnetometer at 10 Hz (zero rows between)", "total"),
    ("VQF 9D, Python loop", "testbed.run_vqf: updateGyr, updateAcc, updateMag (10 Hz), getQuat9D per sample",
     "gyro and accelerometer at 100 Hz, magnetometer at 10 Hz", "total"),
    ("Fusion, Python loop", "testbed.run_fusion: imufusion.Ahrs().update per sample, get_quaternion",
     "gyro (deg/s) and accelerometer (g) at 100 Hz, the latest 10 Hz magnetometer sample held", "total"),
)
FUSION_C = ("Fusion (C)", "fusion_timing.c: FusionAhrsUpdate, FusionAhrsGetQuaternion per sample, a C loop",
            "as Fusion's Python loop (float32)", "total")


def time_peers(seconds=60.0, runs=25, fusion_program=None):
    imu, mag, q_true = hover(seconds)
    n = len(q_true)
    calls = {
        "VQF 9D": (vqf_batch(imu, mag, "VQF", True), Q_NED_FROM_ENU),
        "VQF 6D": (vqf_batch(imu, mag, "VQF", False), Q_NED_FROM_ENU),
        "BasicVQF 9D": (vqf_batch(imu, mag, "BasicVQF", True), Q_NED_FROM_ENU),
        "VQF 9D, Python loop": (lambda: testbed.run_vqf(imu, mag, 0.0), None),
        "Fusion, Python loop": (lambda: testbed.run_fusion(imu, mag, 0.0), None),
    }
    def row(spec, cpu_ns, wall_ns, q_ned):
        name, call_text, given, metric = spec
        return {"name": name, "call": call_text, "given": given, "cpu_ns_per_sample": cpu_ns,
                "wall_ns_per_sample": wall_ns, "error_deg": late_errors(q_ned, q_true), "checked": metric}

    peers = []
    for spec in PEERS:
        call, frame = calls[spec[0]]
        cpu, wall, q = measure(call, runs)
        peers.append(row(spec, cpu / n, wall / n, testbed.to_ned_true_north(q, frame, 0.0) if frame is not None else q))
    if fusion_program:
        cpu, wall, q = fusion_c(fusion_program, imu, mag, runs)
        peers.append(row(FUSION_C, cpu, wall, testbed.to_ned_true_north(q, testbed.Q_NED_FROM_NWU, 0.0)))
    raw = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    conv_cpu, _, _ = measure(lambda: testbed.to_ned_true_north(raw, Q_NED_FROM_ENU, 0.0), runs)
    return {"workload": f"level hover turning at {YAW_RATE} rad/s in yaw; 100 Hz gyro and accelerometer, "
                        f"10 Hz magnetometer; {seconds:g} s; white noise (per sample) {NOISE}",
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "samples": n, "runs": runs, "statistic": "median over the runs",
            "versions": testbed.versions(), "python": platform.python_version(),
            "conversion_ns_per_sample": conv_cpu / n, "peers": peers}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="length of the hover record, s (100 Hz)")
    ap.add_argument("--runs", type=int, default=25, help="timed runs per peer (the median is reported)")
    ap.add_argument("--fusion-c", default=None, help="tools/results/fusion_timing.c's program: the Fusion (C) row")
    ap.add_argument("--out", default=None, help="write the JSON here (default: standard output)")
    a = ap.parse_args(argv)
    if a.seconds * 100 < 4 or a.runs < 1:
        ap.error("need at least 4 samples and one run")
    result = time_peers(a.seconds, a.runs, a.fusion_c)
    text = json.dumps(result, indent=1)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text + "\n")
    else:
        print(text)
    bad = [p["name"] for p in result["peers"] if not math.isfinite(p["error_deg"][p["checked"]])]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
