"""tools/ulog-import LOG.ulg OUT_STEM: a PX4 ULog to the sensor CSV version 2 (OUT_STEM.csv), PX4's
own estimate (OUT_STEM.reference.csv) and, in SITL logs, the simulator's ground truth
(OUT_STEM.groundtruth.csv). Holes are reported on stderr and in the summary, never filled.
Exit status: 0 written, 1 bad input (unreadable log), 2 no IMU in the log."""
import argparse
import sys

import numpy as np

from . import frames
from .launch import writing_outputs
from .holes import format_summary, report_holes, topic_summary
from .sensor_csv import write_reference_csv, write_sensor_csv

PROG = "ulog-import"
IMU_TOPIC = "sensor_combined"
MAG_TOPICS = ("vehicle_magnetometer", "sensor_mag")
GPS_TOPICS = ("vehicle_gps_position", "sensor_gps")
REF_ATT, REF_POS = "vehicle_attitude", "vehicle_local_position"
GT_ATT, GT_POS, GT_GLOBAL = ("vehicle_attitude_groundtruth", "vehicle_local_position_groundtruth",
                             "vehicle_global_position_groundtruth")
TOPICS = [IMU_TOPIC, *MAG_TOPICS, *GPS_TOPICS, REF_ATT, REF_POS, GT_ATT, GT_POS, GT_GLOBAL]


def warn(msg):
    print(f"{PROG}: warning: {msg}", file=sys.stderr)


def _vec(d, base, n=3):
    return np.stack([d[f"{base}[{i}]"].astype(float) for i in range(n)], axis=-1)


def _valid_time(d):
    """The time of validity: timestamp_sample where PX4 logs it, else timestamp (us)."""
    if "timestamp_sample" in d and np.all(d["timestamp_sample"] > 0):
        return d["timestamp_sample"].astype(np.int64)
    return d["timestamp"].astype(np.int64)  # (SITL's ground truth and GPS leave timestamp_sample 0)


def _increasing(t, topic):
    """Indices of the samples kept: strictly increasing time stamps (others are dropped, counted)."""
    keep = np.ones(t.size, dtype=bool)
    last = None
    for i, x in enumerate(t):
        if last is not None and x <= last:
            keep[i] = False
        else:
            last = x
    dropped = int(np.count_nonzero(~keep))
    if dropped:
        warn(f"{topic}: {dropped} sample(s) whose time stamp does not increase: dropped")
    return np.nonzero(keep)[0]


def _topic(ulog, name):
    """The first instance (multi_id 0) of a topic, or None."""
    found = [d for d in ulog.data_list if d.name == name]
    if not found:
        return None
    found.sort(key=lambda d: d.multi_id)
    if len(found) > 1:
        warn(f"{name}: {len(found)} instances in the log, instance {found[0].multi_id} used")
    return found[0].data


def imu_block(d, imu_kind):
    """sensor_combined to imu (increments over the PX4 integration interval) or imu_rate rows."""
    t_all = d["timestamp"].astype(np.int64)
    idx = _increasing(t_all, IMU_TOPIC)
    t = t_all[idx]
    gyro = _vec(d, "gyro_rad")[idx]
    acc = _vec(d, "accelerometer_m_s2")[idx]
    rel = d["accelerometer_timestamp_relative"].astype(np.int64)[idx] if "accelerometer_timestamp_relative" in d else 0
    if np.any(rel != 0):
        warn(f"{IMU_TOPIC}: accelerometer sampled up to {np.max(np.abs(rel))} us away from the gyro: "
             "rows stamped with the gyro's time")
    has_int = "gyro_integral_dt" in d and "accelerometer_integral_dt" in d
    period = float(np.median(np.diff(t))) * 1e-6 if t.size > 1 else float("nan")
    gdt = frames.px4_integral_dt_s(d["gyro_integral_dt"])[idx] if has_int else None
    note = ""
    if imu_kind == "auto":
        # The increments cover the log only when it is not decimated (PX4 logs sensor_combined at a
        # reduced rate in some profiles: then the integrals cover a fraction of each interval and
        # mean rates held over the logged interval are the better record).
        imu_kind = "imu" if has_int and np.median(gdt) >= 0.5 * period else "imu_rate"
        if has_int and imu_kind == "imu_rate":
            warn(f"{IMU_TOPIC}: logged every {period * 1e3:.1f} ms but each sample integrates only "
                 f"{np.median(gdt) * 1e3:.1f} ms (a decimated log): written as rates (imu_rate), the "
                 "interval taken from the time stamps")
    if imu_kind == "imu":
        if not has_int:
            raise SystemExit(f"{PROG}: {IMU_TOPIC} has no gyro_integral_dt: use --imu-kind imu_rate")
        adt = frames.px4_integral_dt_s(d["accelerometer_integral_dt"])[idx]
        bad = ~(gdt > 0)
        if np.any(bad):
            warn(f"{IMU_TOPIC}: {np.count_nonzero(bad)} sample(s) with a zero integration interval: dropped")
        ok = ~bad
        # PX4's gyro_rad and accelerometer_m_s2 are the integrals divided by their intervals: the
        # increments over the gyro's interval are the mean rate and the mean specific force times it.
        dt = gdt[ok]
        cols = {"dt_s": dt}
        for i, a in enumerate("xyz"):
            cols[f"dtheta_{a}_rad"] = gyro[ok, i] * dt
            cols[f"dv_{a}_mps"] = acc[ok, i] * dt
        cover = float(np.sum(dt)) / max((t[-1] - t[0]) * 1e-6, 1e-9)
        note = (f"imu: increments over PX4's integration intervals (median {np.median(dt) * 1e3:.3f} ms; "
                f"accelerometer's {np.median(adt) * 1e3:.3f} ms); they cover {100 * min(cover, 1):.1f} % of the log")
        return ("imu", t[ok], cols), t[ok], note
    cols = {}
    for i, a in enumerate("xyz"):
        cols[f"gyro_{a}_radps"] = gyro[:, i]
        cols[f"accel_{a}_mps2"] = acc[:, i]
    note = f"imu_rate: mean rates of sensor_combined at its own time stamps (median period {period * 1e3:.3f} ms)"
    return ("imu_rate", t, cols), t, note


def mag_block(ulog, combined, only=None):
    for name in MAG_TOPICS if only is None else (only,):
        d = _topic(ulog, name)
        if d is None:
            continue
        v = _vec(d, "magnetometer_ga") if "magnetometer_ga[0]" in d else np.stack(
            [d["x"], d["y"], d["z"]], axis=-1).astype(float)
        t = _valid_time(d)
        idx = _increasing(t, name)
        return name, ("magnetometer", t[idx], {f"mag_{a}_gauss": v[idx, i] for i, a in enumerate("xyz")})
    if only is not None:
        return None, None
    # Old PX4 (sample.ulg) logs the magnetometer inside sensor_combined, each sample repeated until
    # the next one arrives: its own time stamps are timestamp + magnetometer_timestamp_relative.
    if combined is not None and "magnetometer_ga[0]" in combined:
        rel = combined["magnetometer_timestamp_relative"].astype(np.int64)
        valid = rel != -2147483648  # PX4's RELATIVE_TIMESTAMP_INVALID
        t = combined["timestamp"].astype(np.int64)[valid] + rel[valid]
        v = _vec(combined, "magnetometer_ga")[valid]
        _, first = np.unique(t, return_index=True)
        return "sensor_combined.magnetometer_ga", ("magnetometer", t[first],
                                                    {f"mag_{a}_gauss": v[first, i] for i, a in enumerate("xyz")})
    return None, None


def gps_block(ulog):
    for name in GPS_TOPICS:
        d = _topic(ulog, name)
        if d is None:
            continue
        t = _valid_time(d)
        idx = _increasing(t, name)
        lat, lon, alt_e, alt_msl = (a[idx] for a in frames.px4_gps_position(d))
        cols = {"lat_deg": lat, "lon_deg": lon, "alt_m": alt_e,
                "h_acc_m": d["eph"].astype(float)[idx], "v_acc_m": d["epv"].astype(float)[idx],
                "fix_quality": frames.px4_fix_quality(d["fix_type"][idx]),
                "satellites": d["satellites_used"].astype(float)[idx]}
        vel_ok = d["vel_ned_valid"].astype(bool)[idx] if "vel_ned_valid" in d else np.ones(idx.size, bool)
        for c, f in (("vn_mps", "vel_n_m_s"), ("ve_mps", "vel_e_m_s"), ("vd_mps", "vel_d_m_s"),
                     ("vel_acc_mps", "s_variance_m_s")):  # s_variance_m_s: PX4's speed accuracy, m/s
            cols[c] = np.where(vel_ok, d[f].astype(float)[idx], np.nan)
        # An accuracy PX4 reports as 0 or not finite is unknown, not perfect.
        for c in ("h_acc_m", "v_acc_m", "vel_acc_mps"):
            cols[c] = np.where(cols[c] > 0, cols[c], np.nan)
        geoid = alt_e - alt_msl
        return name, ("gps", t[idx], cols), float(np.median(geoid)) if geoid.size else None
    return None, None, None


def _segments(t, counters):
    """Segment id per sample: a new segment after a gap or a reset counter change (no
    interpolation across either)."""
    dt = np.diff(t)
    nominal = np.median(dt) if dt.size else 1
    brk = dt > 3 * nominal
    for c in counters:
        brk |= np.diff(c) != 0
    return np.concatenate([[0], np.cumsum(brk)])


def _interp_segmented(t_out, t, seg, y):
    """y (n x k) at t_out by linear interpolation inside each segment; NaN outside any segment."""
    out = np.full((t_out.size, y.shape[1]), np.nan)
    for s in np.unique(seg):
        m = seg == s
        ts = t[m]
        if ts.size < 2:
            continue
        inside = (t_out >= ts[0]) & (t_out <= ts[-1])
        for k in range(y.shape[1]):
            out[inside, k] = np.interp(t_out[inside], ts, y[m, k])
    return out


def _origin(d, geoid):
    """(lat, lon, ellipsoid height) of the local frame's origin, when PX4 had one."""
    ok = d["xy_global"].astype(bool) if "xy_global" in d else np.ones(d["ref_lat"].size, bool)
    ok &= (d["ref_lat"] != 0) | (d["ref_lon"] != 0)
    if not np.any(ok):
        return None
    lat, lon, alt = (d[k][ok].astype(float) for k in ("ref_lat", "ref_lon", "ref_alt"))
    if np.ptp(lat) > 1e-9 or np.ptp(lon) > 1e-9:
        warn("vehicle_local_position: the origin moved during the log; the last one written")
    # ref_alt is AMSL; the sensor CSV's heights are ellipsoidal: add the receiver's geoid height.
    if geoid is None:
        warn("vehicle_local_position has a global origin but the log no GPS: the origin's height is AMSL "
             "(no geoid height to make it ellipsoidal)")
        return lat[-1], lon[-1], alt[-1]
    return lat[-1], lon[-1], alt[-1] + geoid


def reference(ulog, att_name, pos_name, geoid, global_name=None):
    """(t, q, pos, vel, origin, comments) of an attitude topic with a local-position topic, or None."""
    a = _topic(ulog, att_name)
    if a is None:
        return None
    t = _valid_time(a)
    idx = _increasing(t, att_name)
    t = t[idx]
    q = frames.quat_normalise(_vec(a, "q", 4)[idx])
    pos = vel = None
    origin = None
    comments = []
    p = _topic(ulog, pos_name)
    if p is not None:
        tp = _valid_time(p)
        ip = _increasing(tp, pos_name)
        tp = tp[ip]
        xyz = np.stack([p["x"], p["y"], p["z"]], axis=-1).astype(float)[ip]
        v = np.stack([p["vx"], p["vy"], p["vz"]], axis=-1).astype(float)[ip]
        valid_xy = p["xy_valid"].astype(bool)[ip] if "xy_valid" in p else np.ones(ip.size, bool)
        valid_z = p["z_valid"].astype(bool)[ip] if "z_valid" in p else np.ones(ip.size, bool)
        valid_v = (p["v_xy_valid"].astype(bool)[ip] & p["v_z_valid"].astype(bool)[ip]) if "v_xy_valid" in p \
            else np.ones(ip.size, bool)
        xyz[~valid_xy, :2] = np.nan
        xyz[~valid_z, 2] = np.nan
        v[~valid_v] = np.nan
        counters = [p[c][ip] for c in ("xy_reset_counter", "z_reset_counter") if c in p]
        seg = _segments(tp, counters)
        pos = _interp_segmented(t, tp, seg, xyz)
        vel = _interp_segmented(t, tp, seg, v)
        origin = _origin(p, geoid)
        g = _topic(ulog, global_name) if global_name else None
        if origin is not None and g is not None:
            # SITL leaves the ground truth's ref_alt 0: the origin's height is the global
            # position's height plus the local position's down, at the same instants.
            tg = _valid_time(g)
            h = (g["alt_ellipsoid"] if "alt_ellipsoid" in g else g["alt"]).astype(float)
            if np.all(h == 0) and np.all(origin[2] == 0):
                comments.append(f"the ground truth's local frame: origin at {origin[0]:.9f} {origin[1]:.9f}, height unknown ({global_name} and "
                                f"{pos_name} log all heights as 0): down is about the start height")
                warn(f"{global_name}: all heights 0: the ground truth's origin height is unknown (no '# origin' line)")
                origin = None
            else:
                down = np.interp(tg, tp, xyz[:, 2])
                origin = (origin[0], origin[1], float(np.median(h + down)))
                comments.append(f"origin height: {global_name}'s height plus {pos_name}'s down (median)")
        comments.append(f"position and velocity: {pos_name}, interpolated linearly to the attitude's time "
                        "stamps within each stretch (none across a gap, a reset or an invalid flag)")
        if not np.any(valid_xy):
            comments.append(f"{pos_name} never had a valid horizontal position: north/east empty")
    elif global_name is not None and _topic(ulog, global_name) is not None:
        g = _topic(ulog, global_name)
        tg = _valid_time(g)
        ig = _increasing(tg, global_name)
        lat, lon = g["lat"].astype(float)[ig], g["lon"].astype(float)[ig]
        h = (g["alt_ellipsoid"] if "alt_ellipsoid" in g else g["alt"]).astype(float)[ig]
        origin = (lat[0], lon[0], h[0])
        ned = frames.geodetic_to_ned(lat, lon, h, origin)
        pos = _interp_segmented(t, tg, _segments(tg, []), ned)
        comments.append(f"position: {global_name} about its first point, interpolated to the attitude's time stamps")
    return t, q, pos, vel, origin, comments


def estimator_source(params):
    """Which PX4 estimator wrote vehicle_attitude: SYS_MC_EST_GROUP 0 or 1 (older PX4) ran
    attitude_estimator_q, 2 EKF2; newer PX4 has no such parameter and runs EKF2 unless EKF2_EN = 0."""
    group = params.get("SYS_MC_EST_GROUP")
    if group is not None:
        return "px4-ekf2" if int(group) == 2 else "px4-attitude-estimator-q"
    if int(params.get("EKF2_EN", 1)) == 0 and int(params.get("ATT_EN", 0)) == 1:
        return "px4-attitude-estimator-q"
    return "px4-ekf2"


def _main(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    ap.add_argument("log", help="PX4 ULog file (.ulg)")
    ap.add_argument("out_stem", help="writes OUT_STEM.csv, OUT_STEM.reference.csv (and OUT_STEM.groundtruth.csv)")
    ap.add_argument("--imu-kind", choices=("auto", "imu", "imu_rate"), default="auto",
                    help="increments over PX4's integration intervals (imu) or mean rates (imu_rate); "
                         "auto: imu unless the log is decimated")
    ap.add_argument("--mag-topic", choices=MAG_TOPICS,
                    help="vehicle_magnetometer (PX4's calibrated, body axes; the default when logged) or sensor_mag "
                         "(the raw readings, to calibrate with heliest-magcal)")
    ap.add_argument("--summary", help="also write the per-topic summary to this file")
    args = ap.parse_args(argv)

    from pyulog import ULog  # noqa: PLC0415 (a clear error below if it is missing)
    try:
        ulog = ULog(args.log, TOPICS)
    except Exception as e:  # noqa: BLE001 (pyulog raises ULogException, struct.error, ValueError, ... on a file that is no ULog)
        print(f"{PROG}: {args.log}: cannot read as a ULog: {e}", file=sys.stderr)
        return 1
    present = sorted({d.name for d in ulog.data_list})

    combined = _topic(ulog, IMU_TOPIC)
    if combined is None:
        print(f"{PROG}: {args.log}: no IMU: the log has no '{IMU_TOPIC}' topic (topics read: "
              f"{', '.join(present) or 'none'})", file=sys.stderr)
        return 2
    imu, t_imu, imu_note = imu_block(combined, args.imu_kind)
    blocks = [imu]
    summary = [topic_summary(IMU_TOPIC, t_imu)]
    mag_name, mag = mag_block(ulog, combined, args.mag_topic)
    if mag is None and args.mag_topic:
        warn(f"{args.log}: no '{args.mag_topic}' topic: no magnetometer rows")
    elif mag is None:
        warn(f"{args.log}: no magnetometer (none of {', '.join(MAG_TOPICS)}, nor magnetometer_ga in {IMU_TOPIC})")
    else:
        blocks.append(mag)
        summary.append(topic_summary(mag_name, mag[1]))
    gps_name, gps, geoid = gps_block(ulog)
    if gps is None:
        warn(f"{args.log}: no GPS (neither {' nor '.join(GPS_TOPICS)})")
    else:
        blocks.append(gps)
        summary.append(topic_summary(gps_name, gps[1]))

    ref = reference(ulog, REF_ATT, REF_POS, geoid)
    comments = [f"imported from {args.log.rsplit('/', 1)[-1]} by tools/ulog-import", imu_note,
                f"magnetometer: {mag_name or 'none'}; gps: {gps_name or 'none'} (alt_m ellipsoidal, "
                "h_acc_m/v_acc_m PX4's eph/epv, vel_acc_mps its s_variance_m_s)"]
    origin = ref[4] if ref is not None else None
    n = write_sensor_csv(args.out_stem + ".csv", blocks, comments, origin)
    print(f"{PROG}: wrote {args.out_stem}.csv ({n} rows)", file=sys.stderr)

    # Reference: EKF2's vehicle_attitude, or in old logs the complementary filter's.
    if ref is None:
        warn(f"{args.log}: no '{REF_ATT}': no reference written")
    else:
        t, q, pos, vel, org, cmts = ref
        source = estimator_source(ulog.initial_parameters)
        write_reference_csv(args.out_stem + ".reference.csv", t, q, pos, vel, source, org, cmts)
        summary.append(topic_summary(REF_ATT, t))
        print(f"{PROG}: wrote {args.out_stem}.reference.csv ({t.size} rows, source {source})", file=sys.stderr)
    gt = reference(ulog, GT_ATT, GT_POS, geoid, GT_GLOBAL)
    if gt is not None:
        t, q, pos, vel, org, cmts = gt
        write_reference_csv(args.out_stem + ".groundtruth.csv", t, q, pos, vel, "groundtruth", org, cmts)
        summary.append(topic_summary(GT_ATT, t))
        print(f"{PROG}: wrote {args.out_stem}.groundtruth.csv ({t.size} rows)", file=sys.stderr)

    missing_opt = [x for x in (REF_POS,) if x not in present]
    if missing_opt:
        warn(f"{args.log}: no {', '.join(missing_opt)}: reference without position")
    report_holes(summary, PROG)
    text = format_summary(summary)
    print(text, file=sys.stderr)
    if args.summary:
        with open(args.summary, "w") as f:
            f.write(text + "\n")
    return 0


def main(argv=None):
    return writing_outputs(PROG, _main, argv)


if __name__ == "__main__":
    sys.exit(main())
