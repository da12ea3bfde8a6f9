"""One real log through heliest, compared with the autopilot's own estimate: import (ulog_import),
settings (a preset plus what the log itself says: the magnetic declination at its place and date,
the IMU's rates from its time stamps), heliest-run, and the agreement statistics (compare.py).
tools/make-real-data runs it over every log and writes docs/real-data.md."""
import math
import os
import re
import subprocess
import sys
import tomllib

import numpy as np

from heliest_tools import compare
from heliest_tools.sensor_csv import read_reference_csv, read_sensor_csv

ESTIMATE_TIME = "time[s]"
# The estimate CSV's mode column (EstimatorMode): 0 waiting for attitude, 1 waiting for position,
# 2 navigating.
MODE_WAITING_FOR_ATTITUDE, MODE_WAITING_FOR_POSITION, MODE_NAVIGATING = 0, 1, 2


def declination_deg(log_path, gps_csv_rows=None):
    """(declination in deg, where it came from) for a ULog: the World Magnetic Model (pygeomag's
    WMM coefficients) at the first GPS fix and the log's UTC date when the log has GPS, else the
    autopilot's own declination parameter (EKF2_MAG_DECL or ATT_MAG_DECL), else 0."""
    from pyulog import ULog

    ulog = ULog(log_path)
    names = {d.name for d in ulog.data_list}
    for topic in ("vehicle_gps_position", "sensor_gps"):
        if topic not in names:
            continue
        d = ulog.get_dataset(topic).data
        lat = d.get("latitude_deg", d.get("lat", np.array([])) * 1e-7)
        lon = d.get("longitude_deg", d.get("lon", np.array([])) * 1e-7)
        fix = d.get("fix_type", np.zeros(len(lat)))
        utc = d.get("time_utc_usec", np.zeros(len(lat)))
        ok = np.nonzero((fix >= 3) & (utc > 0) & (np.abs(lat) > 1e-6))[0]
        if len(ok) == 0:
            continue
        i = ok[0]
        year = 1970 + float(utc[i]) / 1e6 / (365.2425 * 86400)
        from pygeomag import GeoMag

        for cof in ("wmm/WMM_2025.COF", "wmm/WMM_2020.COF", "wmm/WMM_2015v2.COF", "wmm/WMM_2010.COF"):
            try:
                r = GeoMag(coefficients_file=cof).calculate(glat=float(lat[i]), glon=float(lon[i]), alt=0.0,
                                                            time=year)
            except ValueError:  # outside this model's five years
                continue
            return float(r.d), (f"World Magnetic Model ({cof.split('/')[-1][:-4]}) at the first 3-D fix "
                                f"{lat[i]:.4f}, {lon[i]:.4f}, {year:.2f}: dip {r.i:.1f} deg, {r.f / 1e5:.3f} G")
    p = ulog.initial_parameters
    for name in ("EKF2_MAG_DECL", "ATT_MAG_DECL"):
        if name in p:
            return float(p[name]), f"the log's {name} parameter (no GPS fix to look the field up at)"
    return 0.0, "none in the log (no GPS, no declination parameter): 0"


def gps_lever_arm(log_path):
    """(the GPS antenna from the IMU in body axes, m; where it came from) from the log's EKF2 parameters
    (EKF2_GPS_POS_* and EKF2_IMU_POS_*: each from the vehicle's reference point, forward-right-down
    as heliest's body axes); zeros when the log has none."""
    from pyulog import ULog

    p = ULog(log_path).initial_parameters
    if not any(f"EKF2_GPS_POS_{a}" in p for a in "XYZ"):
        return [0.0, 0.0, 0.0], "none in the log: 0"
    arm = [float(p.get(f"EKF2_GPS_POS_{a}", 0.0)) - float(p.get(f"EKF2_IMU_POS_{a}", 0.0)) for a in "XYZ"]
    return arm, "the log's EKF2_GPS_POS_* less EKF2_IMU_POS_*"


def field_check(m, ref):
    """The magnetometer's field seen through the reference's attitude: its strength (gauss) and dip
    (deg, down positive), medians over the log. Against the World Magnetic Model's at the place, a
    disturbed or mis-calibrated magnetometer shows (the heading is only as good as this)."""
    if not m or len(m["time_us"]) == 0:
        return None
    t = np.asarray(m["time_us"], dtype=float) * 1e-6
    j = compare.match_times(t, np.asarray(ref["time_us"], dtype=float) * 1e-6, 0.02)
    ok = j >= 0
    if not ok.any():
        return None
    r = compare.rotation_zyx(ref["roll_rad"][j[ok]], ref["pitch_rad"][j[ok]], ref["yaw_rad"][j[ok]])
    b = np.stack([m["mag_x_gauss"], m["mag_y_gauss"], m["mag_z_gauss"]], axis=1)[ok]
    ned = np.einsum("nij,nj->ni", r, b)
    dip = np.degrees(np.arctan2(ned[:, 2], np.hypot(ned[:, 0], ned[:, 1])))
    return {"strength_g": float(np.median(np.linalg.norm(b, axis=1))), "dip_deg": float(np.median(dip)),
            "dip_spread_deg": float(np.percentile(dip, 95) - np.percentile(dip, 5))}


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} as TOML")


def write_toml(path, tables, comments=()):
    """A settings file from {table: {key: value}}, tables with dots ("health.gps") as headers."""
    with open(path, "w") as f:
        for c in comments:
            f.write(f"# {c}\n")
        for name, keys in tables.items():
            f.write(f"\n[{name}]\n")
            for k, v in keys.items():
                f.write(f"{k} = {toml_value(v)}\n")


def flatten(d, prefix=""):
    """{"health": {"gps": {...}}} -> {"health.gps": {...}}: the tables of a settings file."""
    out, scalars = {}, {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            scalars[k] = v
    if scalars:
        out[prefix[:-1]] = scalars
    return out


def settings_for(preset_path, overrides):
    """The preset's tables with overrides ({table: {key: value}}) applied."""
    with open(preset_path, "rb") as f:
        tables = flatten(tomllib.load(f))
    for t, kv in overrides.items():
        tables.setdefault(t, {}).update(kv)
    return tables


def read_estimate(path):
    """heliest-run's estimate CSV as {column: array} (src/io/estimate_csv.hpp's schema)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    cols = {}
    for i, name in enumerate(header):
        vals = []
        for r in rows:
            try:
                vals.append(float(r[i]))
            except (ValueError, IndexError):
                vals.append(float("nan"))  # an absent value
        cols[name] = np.array(vals)
    return cols


SUMMARY_PATTERNS = {
    "attitude_resets": r"attitude resets (\d+)",
    "translation_resets": r"translation resets (\d+)",
    "reinitialisations": r"re-initialisations (\d+)",
    "imu_gaps": r"IMU gaps bridged (\d+)",
}


def parse_summary(stderr):
    """heliest-run's end-of-run counts (its stderr) as a dict."""
    out = {}
    for k, pat in SUMMARY_PATTERNS.items():
        m = re.search(pat, stderr)
        out[k] = int(m.group(1)) if m else None
    for sensor in ("imu", "inclinometers", "compass", "gps"):
        m = re.search(rf"heliest-run: {sensor}: ([a-z ]+); received (\d+), fused (\d+), gated (\d+), invalid (\d+)"
                      rf", saturated (\d+).*?; failures (\d+), recoveries (\d+)", stderr)
        if m:
            out[sensor] = {"health": m.group(1), "received": int(m.group(2)), "fused": int(m.group(3)),
                           "gated": int(m.group(4)), "invalid": int(m.group(5)), "saturated": int(m.group(6)),
                           "failures": int(m.group(7)), "recoveries": int(m.group(8))}
    return out


def agreement(est, ref, max_gap_s=0.02):
    """Attitude and position agreement of an estimate with a reference (read_reference_csv)."""
    t_est = est[ESTIMATE_TIME]
    t_ref = np.asarray(ref["time_us"], dtype=float) * 1e-6
    j = compare.match_times(t_est, t_ref, max_gap_s)
    have_att = (j >= 0) & (est["mode"] != MODE_WAITING_FOR_ATTITUDE)
    jj = j[have_att]
    r_est = compare.rotation_zyx(est["phi[rad]"][have_att], est["theta[rad]"][have_att], est["psi[rad]"][have_att])
    r_ref = compare.rotation_zyx(ref["roll_rad"][jj], ref["pitch_rad"][jj], ref["yaw_rad"][jj])
    out = {
        "span_s": float(t_est[-1] - t_est[0]) if len(t_est) else 0.0,
        "attitude_samples": int(have_att.sum()),
        "attitude_deg": compare.stats(np.degrees(compare.rotation_angle(r_est, r_ref))),
        "tilt_deg": compare.stats(np.degrees(compare.tilt_angle(r_est, r_ref))),
        "heading_deg": compare.stats(np.degrees(compare.heading_difference(est["psi[rad]"][have_att],
                                                                           ref["yaw_rad"][jj]))),
        "series": {"t": t_est[have_att], "est": np.degrees(np.stack([est["phi[rad]"], est["theta[rad]"],
                                                                     est["psi[rad]"]], axis=1)[have_att]),
                   "ref": np.degrees(np.stack([ref["roll_rad"][jj], ref["pitch_rad"][jj], ref["yaw_rad"][jj]],
                                              axis=1))},
    }
    nav = (j >= 0) & (est["mode"] == MODE_NAVIGATING)
    pos_ref = np.stack([ref["north_m"], ref["east_m"], ref["down_m"]], axis=1)
    jn = j[nav]
    ok = np.all(np.isfinite(pos_ref[jn]), axis=1) if len(jn) else np.zeros(0, dtype=bool)
    if ok.any():
        p_est = np.stack([est["north[m]"], est["east[m]"], est["down[m]"]], axis=1)[nav][ok]
        d = p_est - pos_ref[jn][ok]
        out["horizontal_m"] = compare.stats(np.hypot(d[:, 0], d[:, 1]))
        out["vertical_m"] = compare.stats(d[:, 2])
        out["position_series"] = {"t": t_est[nav][ok], "est": p_est, "ref": pos_ref[jn][ok]}
    return out


def run_log(log_path, work, heliest_run, preset, python=sys.executable, tools_dir=None):
    """Imports, runs and compares one log; returns a dict for the report (never raises on a log
    heliest cannot use: the reason goes into 'error')."""
    name = os.path.splitext(os.path.basename(log_path))[0]
    stem = os.path.join(work, name)
    tools_dir = tools_dir or os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    res = {"log": os.path.basename(log_path), "work_dir": work}
    imp = subprocess.run([python, os.path.join(tools_dir, "ulog-import"), log_path, stem,
                          "--summary", stem + ".summary.txt"], capture_output=True, text=True)
    res["import_stderr"] = imp.stderr
    if imp.returncode != 0:
        res["error"] = f"import failed ({imp.returncode}): {imp.stderr.strip().splitlines()[-1:]}"
        return res
    ref, meta = read_reference_csv(stem + ".reference.csv")
    res["reference_source"] = meta["source"] or "?"
    decl, decl_from = declination_deg(log_path)
    res["declination"] = (decl, decl_from)
    sensors = read_sensor_csv(stem + ".csv", kinds=("magnetometer", "gps"))
    res["field"] = field_check(sensors["magnetometer"], ref)
    gps = sensors["gps"]
    if gps and len(gps["time_us"]):
        eph = np.asarray(gps["h_acc_m"], dtype=float)
        res["median_eph"] = float(np.nanmedian(eph)) if np.isfinite(eph).any() else None
    # The logs give the IMU (gyro and accelerometer together, PX4's sensor_combined), no separate
    # accelerometer stream: the tilt comes from the IMU's own specific force.
    overrides = {"estimator": {"magnetic_declination": math.radians(decl), "tilt_from_imu": True}}
    settings = stem + ".settings.toml"
    write_toml(settings, settings_for(preset, overrides),
               [f"{os.path.basename(preset)} with the magnetic declination of this log ({decl_from}) and the tilt "
                "from the IMU's specific force"])
    res["settings"] = settings
    origin = meta["origin"]

    def command(settings_path, out_csv):
        """heliest-run on this log's sensor CSV with these settings (the NED origin PX4's, if any)."""
        c = [heliest_run, "--csv", stem + ".csv", "--config", settings_path, "--out", out_csv]
        return c + (["--origin", ",".join(repr(float(x)) for x in origin)] if origin else [])

    cmd = command(settings, stem + ".estimate.csv")
    run = subprocess.run(cmd, capture_output=True, text=True)
    res["run_stderr"] = run.stderr
    res["command"] = cmd
    if run.returncode != 0:
        res["error"] = f"heliest-run failed ({run.returncode}): {run.stderr.strip().splitlines()[-1:]}"
        return res
    res["counts"] = parse_summary(run.stderr)
    est = read_estimate(stem + ".estimate.csv")
    res["vs_reference"] = agreement(est, ref)
    aligned = est[ESTIMATE_TIME][est["mode"] != MODE_WAITING_FOR_ATTITUDE]
    if len(aligned):
        res["peers"] = peers_agreement(stem + ".csv", ref, math.radians(decl), float(aligned[0]))
        if not res["peers"]:
            res["peers_skipped"] = ("not run: the peers take IMU increments (kind imu) and magnetometer "
                                    "samples, and the sensor CSV lacks one of them")
    gt = stem + ".groundtruth.csv"
    truth = read_reference_csv(gt)[0] if os.path.exists(gt) else None
    if truth is not None:
        res["vs_groundtruth"] = agreement(est, truth)
        res["px4_vs_groundtruth"] = agreement(reference_as_estimate(ref), truth)
    if gps and len(gps["time_us"]):
        # The navigation frame where PX4's local frame has its origin, else (heliest-run's own
        # origin then) at the first fix.
        frame = origin or (float(gps["lat_deg"][0]), float(gps["lon_deg"][0]), float(gps["alt_m"][0]))
        res["coupled"] = run_coupled(stem, preset, overrides, command, frame, log_path, ref, truth)
    else:
        res["coupled"] = {"error": "not run: no GPS fix in the log (the coupled mode navigates from the first)"}
    return res


def run_coupled(stem, preset, overrides, command, origin, log_path, ref, truth):
    """The same log through the coupled mode ([estimator] filter = "coupled"): the same settings, with
    the navigation frame's latitude and height those of origin (lat deg, lon deg, alt m: gravity and
    the Earth's rate there) and the GPS antenna's lever arm from the log's parameters. command(settings,
    out_csv) is run_log's heliest-run command line."""
    arm, arm_from = gps_lever_arm(log_path)
    co = {**overrides, "estimator": {**overrides["estimator"], "filter": "coupled"},
          # (the origin's altitude as the height: PX4's is above mean sea level, tens of metres off the
          # ellipsoid, 1e-4 m/s^2 of gravity)
          "coupled": {"latitude": math.radians(float(origin[0])), "height": float(origin[2]), "lever_arm": arm}}
    settings = stem + ".coupled.toml"
    write_toml(settings, settings_for(preset, co),
               [f"as {os.path.basename(stem)}.settings.toml, in the coupled mode; lever arm: {arm_from}"])
    out_csv = stem + ".coupled.estimate.csv"
    ccmd = command(settings, out_csv)
    run = subprocess.run(ccmd, capture_output=True, text=True)
    res = {"run_stderr": run.stderr, "command": ccmd, "lever_arm": arm, "lever_arm_from": arm_from}
    if run.returncode != 0:
        res["error"] = f"heliest-run failed ({run.returncode}): {run.stderr.strip().splitlines()[-1:]}"
        return res
    res["counts"] = parse_summary(run.stderr)
    est = read_estimate(out_csv)
    res["vs_reference"] = agreement(est, ref)
    res["vs_reference"].pop("series", None)
    res["vs_reference"].pop("position_series", None)
    if truth is not None:
        res["vs_groundtruth"] = agreement(est, truth)
    return res


# The peers of issue 13 on the same samples: VQF and Fusion with their defaults, Madgwick with the
# gain its grid chose on the simulated test bed (docs/results.md, "Test bed"), none of them tuned
# against these logs' references.
PEERS = ("VQF", "Madgwick", "Fusion")
PEER_MADGWICK_GAIN = 0.05


def peers_agreement(csv_path, ref, declination_rad, t_from):
    """{peer: agreement(...)} of the published orientation filters run on the log's own IMU and
    magnetometer samples (testbed.py's runners: body to NED, true north), judged from t_from (s: when
    heliest had aligned, so that all are judged over the same span); {} without magnetometer samples."""
    from heliest_tools import frames, testbed

    imu, mag = testbed.read_trial(csv_path)
    if len(imu["dt"]) == 0 or len(mag["time_us"]) == 0:
        return {}
    t = np.asarray(imu["time_us"], dtype=float) * 1e-6
    mode = np.where(t >= t_from, MODE_WAITING_FOR_POSITION, MODE_WAITING_FOR_ATTITUDE)
    runs = {"VQF": lambda: testbed.run_vqf(imu, mag, declination_rad),
            "Madgwick": lambda: testbed.run_madgwick(imu, mag, declination_rad, PEER_MADGWICK_GAIN),
            "Fusion": lambda: testbed.run_fusion(imu, mag, declination_rad)}
    out = {}
    for name in PEERS:
        roll, pitch, yaw = frames.euler_zyx(runs[name]())
        est = {ESTIMATE_TIME: t, "phi[rad]": roll, "theta[rad]": pitch, "psi[rad]": yaw, "mode": mode,
               "north[m]": np.full(len(t), np.nan), "east[m]": np.full(len(t), np.nan), "down[m]": np.full(len(t), np.nan)}
        a = agreement(est, ref)
        a.pop("series", None)
        out[name] = a
    return out


def reference_as_estimate(ref):
    """A reference CSV in the estimate's columns, so the autopilot's own estimate can be compared
    with ground truth by the same code."""
    t = np.asarray(ref["time_us"], dtype=float) * 1e-6
    est = {ESTIMATE_TIME: t, "phi[rad]": ref["roll_rad"], "theta[rad]": ref["pitch_rad"], "psi[rad]": ref["yaw_rad"],
           "north[m]": ref["north_m"], "east[m]": ref["east_m"], "down[m]": ref["down_m"]}
    pos = np.isfinite(np.asarray(ref["north_m"], dtype=float))
    est["mode"] = np.where(pos, MODE_NAVIGATING, MODE_WAITING_FOR_POSITION)
    return est
