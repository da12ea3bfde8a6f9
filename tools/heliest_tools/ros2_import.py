"""tools/ros2bag-import BAG OUT_STEM: a ROS 2 bag (rosbags) to the sensor CSV version 2 (OUT_STEM.csv)
and, when the IMU publishes an orientation, a reference (OUT_STEM.reference.csv). Topics found by
type: sensor_msgs/msg/Imu (rates and specific force, body FLU -> FRD: kind imu_rate),
sensor_msgs/msg/MagneticField (tesla -> gauss, FLU -> FRD), sensor_msgs/msg/NavSatFix (position
covariance ENU -> the per-axis accuracies), geometry_msgs/msg/TwistStamped or
TwistWithCovarianceStamped (GPS velocity, ENU -> NED). Times are the messages' header stamps (the
time of validity). Holes reported, never filled.
Exit status: 0 written, 1 bad input, 2 no IMU in the bag."""
import argparse
import math
import sys

import numpy as np

from . import frames
from .launch import writing_outputs
from .holes import format_summary, report_holes, topic_summary
from .sensor_csv import write_reference_csv, write_sensor_csv

PROG = "ros2bag-import"
IMU, MAG, FIX = "sensor_msgs/msg/Imu", "sensor_msgs/msg/MagneticField", "sensor_msgs/msg/NavSatFix"
TWIST = ("geometry_msgs/msg/TwistStamped", "geometry_msgs/msg/TwistWithCovarianceStamped")
# NavSatStatus.status (-1 no fix, 0 fix, 1 SBAS, 2 GBAS) to fix_quality (0 none, 1 GPS, 2 DGPS)
_STATUS = {-1: 0, 0: 1, 1: 2, 2: 2}
VEL_PAIR_US = 50_000  # a velocity message pairs with a fix stamped within 50 ms


def warn(msg):
    print(f"{PROG}: warning: {msg}", file=sys.stderr)


def stamp_us(header, bag_ns):
    t = int(header.stamp.sec) * 1_000_000 + int(round(int(header.stamp.nanosec) / 1000))
    return t if t > 0 else int(round(bag_ns / 1000))


def _vec(v):
    return [v.x, v.y, v.z]


def _reader(path):
    """rosbags' reader; the standard message types for a bag that stores no definitions."""
    from pathlib import Path  # noqa: PLC0415
    from rosbags.highlevel import AnyReader  # noqa: PLC0415
    from rosbags.typesys import Stores, get_typestore  # noqa: PLC0415
    return AnyReader([Path(path)], default_typestore=get_typestore(Stores.LATEST))


def read_bag(path, topics):
    """{topic: [(t_us, msg)]} for the topics asked, in bag order."""
    out = {t: [] for t in topics}
    with _reader(path) as reader:
        conns = [c for c in reader.connections if c.topic in topics]
        for conn, bag_ns, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            out[conn.topic].append((stamp_us(msg.header, bag_ns), msg))
    return out


def bag_topics(path):
    with _reader(path) as reader:
        return {c.topic: c.msgtype for c in reader.connections}


def _sorted(samples, topic):
    samples = sorted(samples, key=lambda x: x[0])
    t = np.array([s[0] for s in samples], dtype=np.int64)
    keep = np.concatenate([[True], np.diff(t) > 0]) if t.size else np.zeros(0, bool)
    if np.any(~keep):
        warn(f"{topic}: {np.count_nonzero(~keep)} message(s) with a repeated time stamp: dropped")
    return t[keep], [s[1] for s, k in zip(samples, keep) if k]


def pick(types, wanted, given, what):
    if given:
        if given not in types:
            raise SystemExit(f"{PROG}: no topic '{given}' in the bag (topics: {', '.join(sorted(types))})")
        return given
    found = sorted(t for t, ty in types.items() if ty in wanted)
    if len(found) > 1:
        warn(f"{len(found)} {what} topics ({', '.join(found)}): {found[0]} used (choose with an option)")
    return found[0] if found else None


def _main(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("bag", help="ROS 2 bag directory (or file)")
    ap.add_argument("out_stem")
    ap.add_argument("--imu-topic")
    ap.add_argument("--mag-topic")
    ap.add_argument("--fix-topic")
    ap.add_argument("--vel-topic")
    ap.add_argument("--vel-acc-mps", type=float,
                    help="1-sigma accuracy of a TwistStamped velocity (it carries none); without it such "
                         "velocities are not written")
    args = ap.parse_args(argv)
    try:
        types = bag_topics(args.bag)
    except Exception as e:  # noqa: BLE001 (rosbags raises its own errors on a directory that is no bag)
        print(f"{PROG}: {args.bag}: cannot read as a ROS 2 bag: {e}", file=sys.stderr)
        return 1
    imu_t = pick(types, (IMU,), args.imu_topic, "IMU")
    if imu_t is None:
        print(f"{PROG}: {args.bag}: no IMU: no {IMU} topic (topics: {', '.join(sorted(types)) or 'none'})",
              file=sys.stderr)
        return 2
    mag_t = pick(types, (MAG,), args.mag_topic, "magnetometer")
    fix_t = pick(types, (FIX,), args.fix_topic, "GPS")
    vel_t = pick(types, TWIST, args.vel_topic, "velocity")
    for name, t in (("magnetometer", mag_t), ("GPS", fix_t)):
        if t is None:
            warn(f"{args.bag}: no {name} ({MAG if name == 'magnetometer' else FIX} topic)")
    data = read_bag(args.bag, [t for t in (imu_t, mag_t, fix_t, vel_t) if t])

    t, msgs = _sorted(data[imu_t], imu_t)
    gyro = frames.flu_to_frd(np.array([_vec(m.angular_velocity) for m in msgs]))
    acc = frames.flu_to_frd(np.array([_vec(m.linear_acceleration) for m in msgs]))
    blocks = [("imu_rate", t, {**{f"gyro_{a}_radps": gyro[:, i] for i, a in enumerate("xyz")},
                               **{f"accel_{a}_mps2": acc[:, i] for i, a in enumerate("xyz")}})]
    summary = [topic_summary(imu_t, t)]
    has_q = [m for m in msgs if m.orientation_covariance[0] != -1]
    ref = None
    if has_q:
        q_enu = np.array([[m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z] for m in msgs])
        ref = (t, frames.ros_quat_to_ned_frd(q_enu))

    if mag_t:
        tm, mm = _sorted(data[mag_t], mag_t)
        v = frames.flu_to_frd(np.array([_vec(m.magnetic_field) for m in mm])) * frames.GAUSS_PER_TESLA
        blocks.append(("magnetometer", tm, {f"mag_{a}_gauss": v[:, i] for i, a in enumerate("xyz")}))
        summary.append(topic_summary(mag_t, tm))

    if fix_t:
        tf, fm = _sorted(data[fix_t], fix_t)
        n = len(fm)
        known = np.array([m.position_covariance_type != 0 for m in fm])
        var = frames.enu_cov_to_ned_diag(np.array([list(m.position_covariance) for m in fm]))
        cols = {"lat_deg": np.array([m.latitude for m in fm]), "lon_deg": np.array([m.longitude for m in fm]),
                "alt_m": np.array([m.altitude for m in fm]),  # NavSatFix: height above the WGS-84 ellipsoid
                "h_acc_m": np.where(known, np.sqrt(0.5 * (var[:, 0] + var[:, 1])), np.nan),
                "v_acc_m": np.where(known, np.sqrt(var[:, 2]), np.nan),
                "fix_quality": np.array([_STATUS.get(int(m.status.status), 0) for m in fm]),
                "satellites": np.full(n, np.nan)}
        vel = np.full((n, 3), np.nan)
        vacc = np.full(n, np.nan)
        if vel_t:
            tv, vm = _sorted(data[vel_t], vel_t)
            lin = frames.enu_to_ned(np.array([_vec(m.twist.twist.linear if hasattr(m.twist, "twist")
                                                    else m.twist.linear) for m in vm]))
            if hasattr(vm[0].twist, "covariance"):
                cv = np.array([math.sqrt(max(0.0, (m.twist.covariance[0] + m.twist.covariance[7]) / 2)) for m in vm])
            elif args.vel_acc_mps is not None:
                cv = np.full(len(vm), args.vel_acc_mps)
            else:
                cv = None
                warn(f"{vel_t}: TwistStamped carries no accuracy: velocities not written (give --vel-acc-mps)")
            if cv is not None and tv.size:
                j = np.clip(np.searchsorted(tv, tf), 0, tv.size - 1)
                j = np.where((j > 0) & (np.abs(tv[j - 1] - tf) < np.abs(tv[j] - tf)), j - 1, j)
                near = np.abs(tv[j] - tf) <= VEL_PAIR_US
                vel[near] = lin[j[near]]
                vacc[near] = cv[j[near]]
                if np.any(~near):
                    warn(f"{vel_t}: {np.count_nonzero(~near)} fix(es) without a velocity within "
                         f"{VEL_PAIR_US / 1000:g} ms: velocity empty there")
        cols.update({"vn_mps": vel[:, 0], "ve_mps": vel[:, 1], "vd_mps": vel[:, 2], "vel_acc_mps": vacc})
        blocks.append(("gps", tf, cols))
        summary.append(topic_summary(fix_t, tf))
        if not np.all(known):
            warn(f"{fix_t}: {np.count_nonzero(~known)} fix(es) with an unknown covariance: accuracy empty")

    comments = [f"imported from {args.bag.rstrip('/').rsplit('/', 1)[-1]} by tools/ros2bag-import",
                f"imu_rate: {imu_t} (body FLU converted to FRD); magnetometer: {mag_t or 'none'} (tesla to gauss, "
                f"FLU to FRD); gps: {fix_t or 'none'} (covariance ENU to per-axis sigma), velocity: {vel_t or 'none'} "
                "(ENU to NED)"]
    rows = write_sensor_csv(args.out_stem + ".csv", blocks, comments)
    print(f"{PROG}: wrote {args.out_stem}.csv ({rows} rows)", file=sys.stderr)
    if ref is not None:
        write_reference_csv(args.out_stem + ".reference.csv", ref[0], ref[1], source="ros2-imu-orientation",
                            comments=[f"attitude: the orientation of {imu_t} (ENU/FLU converted to NED/FRD)"])
        print(f"{PROG}: wrote {args.out_stem}.reference.csv ({ref[0].size} rows)", file=sys.stderr)
    report_holes(summary, PROG)
    print(format_summary(summary), file=sys.stderr)
    return 0


def main(argv=None):
    return writing_outputs(PROG, _main, argv)


if __name__ == "__main__":
    sys.exit(main())
