"""docs/real-data.md: every log of the real-data folder through heliest (real_data.run_log), side
by side with the autopilot's own estimate (and ground truth in SITL logs), with plots.

usage: tools/make-real-data [--build BUILD] [--logs DIR] [--preset FILE] [--out FILE] [--allow-dirty]
The document is generated, never edited; it names the commit it was made from (refused from a work
tree with uncommitted changes unless --allow-dirty)."""
import argparse
import datetime
import math
import os
import platform
import re
import subprocess
import sys
import tempfile

import numpy as np

from heliest_tools.real_data import PEER_MADGWICK_GAIN, PEERS, run_log

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# The goals of issue 12, stated for the calm logs and the SITL log with the MEMS preset.
GOAL_ATTITUDE_RMS_DEG = 0.5
# Issue 14's goal for the coupled mode on the real logs.
GOAL_COUPLED_ATTITUDE_RMS_DEG = 1.0
# The logs the goals are stated for: the calm real ones and the SITL ones (the README of the folder).
CALM_AND_SITL = ("sample.ulg", "sample_log_small.ulg", "sample_logging_tagged_and_default_params.ulg",
                 "sample_px4_events.ulg")


def fmt(x, digits=2):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.{digits}f}"


def plot(res, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = res["vs_reference"]["series"]
    pos = res["vs_reference"].get("position_series")
    rows = 4 if pos is not None else 3
    fig, ax = plt.subplots(rows, 1, figsize=(9, 2.1 * rows), sharex=True)
    t0 = a["t"][0] if len(a["t"]) else 0.0
    for k, name in enumerate(("roll", "pitch", "yaw")):
        ax[k].plot(a["t"] - t0, a["ref"][:, k], "k-", lw=1.0, label=f"PX4 ({res['reference_source']})")
        ax[k].plot(a["t"] - t0, a["est"][:, k], "C1-", lw=0.8, label="heliest")
        ax[k].set_ylabel(f"{name} [deg]")
        ax[k].grid(alpha=0.3)
    ax[0].legend(loc="upper right", fontsize=8)
    if pos is not None:
        d = pos["est"] - pos["ref"]
        ax[3].plot(pos["t"] - t0, np.hypot(d[:, 0], d[:, 1]), "C0-", lw=0.8, label="horizontal")
        ax[3].plot(pos["t"] - t0, np.abs(d[:, 2]), "C2-", lw=0.8, label="vertical")
        ax[3].set_ylabel("|heliest - PX4| [m]")
        ax[3].legend(loc="upper right", fontsize=8)
        ax[3].grid(alpha=0.3)
    ax[-1].set_xlabel("time since the attitude is aligned [s]")
    fig.suptitle(res["log"], fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)


def triple(st):
    """RMS / p95 / max of a stats() dict, or '-'."""
    if not st or not st.get("n"):
        return "-"
    return f"{fmt(st['rms'])} / {fmt(st['p95'])} / {fmt(st['max'])}"


def findings(r):
    """Facts about a log's run, each from a measured number and a stated rule (nothing hand-written
    per log)."""
    out = []
    if "error" in r:
        return [f"not run: {r['error']}"]
    a = r["vs_reference"]
    f = r.get("field")
    wmm = re.search(r"dip ([-0-9.]+) deg, ([0-9.]+) G", r["declination"][1])
    if f and wmm:
        dip, strength = float(wmm.group(1)), float(wmm.group(2))
        if abs(f["dip_deg"] - dip) > 10 or abs(f["strength_g"] / strength - 1) > 0.3:
            out.append(f"the magnetometer reads a dip of {f['dip_deg']:.1f} deg and {f['strength_g']:.3f} G where the "
                       f"World Magnetic Model has {dip:.1f} deg and {strength:.3f} G: a disturbed or mis-calibrated "
                       f"field; heliest's heading follows it and is {a['heading_deg']['rms']:.1f} deg RMS from "
                       f"{r['reference_source']}'s")
    elif f and f["dip_spread_deg"] > 20:
        out.append(f"the field's dip through the reference attitude spreads over {f['dip_spread_deg']:.0f} deg "
                   f"(strength {f['strength_g']:.2f} G): the field is disturbed (no GPS fix to compare with the "
                   f"World Magnetic Model); heliest's heading is {a['heading_deg']['rms']:.1f} deg RMS from "
                   f"{r['reference_source']}'s")
    m = re.search(r"IMU interval from its time tags (\d+) us", r.get("run_stderr", ""))
    imu = r.get("counts", {}).get("imu")
    if m and int(m.group(1)) > 50000:
        out.append(f"the log holds the IMU only every {int(m.group(1)) / 1000:.0f} ms (decimated logging): too "
                   "coarse to integrate faithfully (the attitude and velocity between samples are guessed), so no "
                   "estimate from it, heliest's included, can be judged")
    elif imu and imu["received"] > 0 and imu["fused"] < 0.95 * imu["received"]:
        out.append(f"only {imu['fused']} of {imu['received']} IMU samples used")
    if not out:
        pos = a.get("horizontal_m", {}).get("rms")
        out.append(f"attitude {a['attitude_deg']['rms']:.2f} deg RMS from {r['reference_source']}'s (tilt "
                   f"{a['tilt_deg']['rms']:.2f}, heading {a['heading_deg']['rms']:.2f})"
                   + (f", horizontal position {pos:.2f} m RMS" if pos is not None else ""))
    return out


def judged_against(r):
    """(result key, name) of what a log's run is judged against: ground truth in a SITL log that has
    it, else the autopilot's own estimate."""
    if "vs_groundtruth" in r:
        return "vs_groundtruth", "ground truth"
    return "vs_reference", r["reference_source"]


def field_cell(f):
    if not f:
        return "-"
    return f"{f['strength_g']:.3f} G, {f['dip_deg']:.1f} deg ({f['dip_spread_deg']:.1f})"


def counts_cell(c, sensor):
    s = (c or {}).get(sensor)
    if not s:
        return "-"
    return f"{s['fused']}/{s['received']} fused, {s['gated']} gated, {s['failures']} failures ({s['health']})"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--logs", default=os.environ.get("HELIEST_REALDATA", os.path.join(ROOT, "..", "shared",
                                                                                      "realdata")))
    ap.add_argument("--preset", default=os.path.join(ROOT, "configs", "mems.toml"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "real-data.md"))
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"))
    ap.add_argument("--allow-dirty", action="store_true")
    args = ap.parse_args(argv)

    prov = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "results", "provenance.py"), ROOT]
                          + (["--allow-dirty"] if args.allow_dirty else []), capture_output=True, text=True)
    if prov.returncode != 0:
        sys.stderr.write("make-real-data: " + prov.stderr)
        return prov.returncode
    commit = prov.stdout.strip()
    heliest_run = os.path.join(args.build, "tools", "heliest-run", "heliest-run")
    if not os.access(heliest_run, os.X_OK):
        sys.stderr.write(f"make-real-data: no {heliest_run}: build first (tools/run-tests or cmake --build)\n")
        return 2
    if not os.path.isdir(args.logs):
        sys.stderr.write(f"make-real-data: no log folder {args.logs} (give --logs or HELIEST_REALDATA)\n")
        return 2
    logs = sorted(f for f in os.listdir(args.logs) if f.endswith(".ulg"))
    os.makedirs(args.figures, exist_ok=True)
    results = []
    with tempfile.TemporaryDirectory(prefix="heliest-real-") as work:
        for f in logs:
            sys.stderr.write(f"make-real-data: {f}\n")
            r = run_log(os.path.join(args.logs, f), work, heliest_run, args.preset)
            if "vs_reference" in r and r["vs_reference"]["attitude_samples"] > 0:
                png = os.path.join(args.figures, f"real-{os.path.splitext(f)[0]}.png")
                plot(r, png)
                r["figure"] = os.path.relpath(png, os.path.dirname(args.out))
            results.append(r)
    write_report(args.out, results, commit, os.path.relpath(args.preset, ROOT))
    sys.stderr.write(f"make-real-data: wrote {args.out}\n")
    return 0


def write_report(path, results, commit, preset):
    L = []
    w = L.append
    w("# heliest on real flight logs")
    w("")
    w(f"Generated by `tools/make-real-data` from commit {commit} on {datetime.date.today().isoformat()} "
      f"({platform.machine()}); never edited by hand. The logs are the six public PX4 logs of the "
      "real-data folder (`../shared/realdata/`, its README gives their sources and licence); the importer and "
      "its conventions are in [tools-real-data.md](tools-real-data.md).")
    w("")
    w("For each log: `tools/ulog-import` writes the sensor CSV (version 2) and PX4's own estimate; heliest-run "
      f"runs it with the preset `{preset}` (data-sheet figures, [settings.md](settings.md)) and what the log "
      "itself gives: the IMU interval from its time stamps, each GPS fix's own accuracy, the NED origin of PX4's "
      "local frame, and the magnetic declination at the log's place and date. Nothing is tuned against PX4's "
      "estimate. Attitude agreement is the angle of the rotation between the two attitudes; tilt is the angle "
      "between their down axes (roll and pitch without heading).")
    w("")
    w("| log | reference | span [s] | attitude RMS / p95 / max [deg] | tilt RMS [deg] | heading RMS [deg] "
      "| horizontal RMS / p95 / max [m] | vertical RMS / p95 / max [m] | resets (att./transl./re-init.) |")
    w("|---|---|---|---|---|---|---|---|---|")
    for r in results:
        if "error" in r:
            w(f"| `{r['log']}` | - | - | {r['error']} | | | | | |")
            continue
        a = r["vs_reference"]
        c = r.get("counts", {})
        w(f"| `{r['log']}` | {r['reference_source']} | {fmt(a['span_s'], 1)} | "
          f"{fmt(a['attitude_deg']['rms'])} / {fmt(a['attitude_deg']['p95'])} / {fmt(a['attitude_deg']['max'])} | "
          f"{fmt(a['tilt_deg']['rms'])} | {fmt(a['heading_deg']['rms'])} | "
          f"{triple(a.get('horizontal_m'))} | {triple(a.get('vertical_m'))} | "
          f"{c.get('attitude_resets', '-')}/{c.get('translation_resets', '-')}/{c.get('reinitialisations', '-')} |")
    w("")
    w("heliest beside the published orientation filters of issue 13 on the same IMU and magnetometer samples, "
      "against the same reference and over the same span (from heliest's alignment): VQF "
      f"and Fusion with their defaults, Madgwick with gain {PEER_MADGWICK_GAIN} (the best of its grid on the "
      "simulated test bed, [results.md](results.md)); attitude / tilt / heading RMS [deg]:")
    w("")
    w("| log | " + " | ".join(("heliest",) + PEERS) + " |")
    w("|---|" + "---|" * (1 + len(PEERS)))

    def cell(a):
        return f"{fmt(a['attitude_deg']['rms'])} / {fmt(a['tilt_deg']['rms'])} / {fmt(a['heading_deg']['rms'])}"

    for r in results:
        if "error" in r or "peers" not in r:
            continue
        if not r["peers"]:
            w(f"| `{r['log']}` | {cell(r['vs_reference'])} | {r.get('peers_skipped', 'not run')} | | |")
            continue
        w(f"| `{r['log']}` | {cell(r['vs_reference'])} | " + " | ".join(cell(r["peers"][p]) for p in PEERS) + " |")
    gt = [r for r in results if "vs_groundtruth" in r]
    if gt:
        w("")
        w("Against the simulator's ground truth (SITL logs), heliest and PX4's EKF2 side by side:")
        w("")
        w("| log | who | attitude RMS / max [deg] | tilt RMS [deg] | heading RMS [deg] | horizontal RMS [m] | "
          "vertical RMS [m] |")
        w("|---|---|---|---|---|---|---|")
        for r in gt:
            for who, key in (("heliest", "vs_groundtruth"), ("PX4 EKF2", "px4_vs_groundtruth")):
                a = r[key]
                w(f"| `{r['log']}` | {who} | {fmt(a['attitude_deg']['rms'])} / {fmt(a['attitude_deg']['max'])} | "
                  f"{fmt(a['tilt_deg']['rms'])} | {fmt(a['heading_deg']['rms'])} | "
                  f"{fmt(a.get('horizontal_m', {}).get('rms'))} | {fmt(a.get('vertical_m', {}).get('rms'))} |")
    w("")
    w("Issue 12's goals on the calm logs and the SITL logs, with the MEMS preset: attitude within "
      f"{GOAL_ATTITUDE_RMS_DEG} deg RMS of PX4's estimate (of ground truth in a SITL log that has it), "
      "position within the receiver's stated accuracy (its median eph), no reset, no failed sensor:")
    w("")
    w("| log | against | attitude RMS [deg] | horizontal RMS [m] / median eph [m] | resets | failed sensors | met |")
    w("|---|---|---|---|---|---|---|")
    for r in results:
        if r["log"] not in CALM_AND_SITL or "error" in r:
            continue
        key, against = judged_against(r)
        a = r[key]
        c = r.get("counts", {})
        resets = sum(c.get(k) or 0 for k in ("attitude_resets", "translation_resets", "reinitialisations"))
        failed = [s for s in ("inclinometers", "compass", "gps") if (c.get(s) or {}).get("failures")]
        pos = a.get("horizontal_m", {}).get("rms")
        eph = r.get("median_eph")
        ok_att = a["attitude_deg"]["rms"] <= GOAL_ATTITUDE_RMS_DEG
        ok_pos = pos is None or eph is None or pos <= eph
        met = ok_att and ok_pos and resets == 0 and not failed
        w(f"| `{r['log']}` | {against} | {fmt(a['attitude_deg']['rms'])} | {fmt(pos)} / {fmt(eph)} | {resets} | "
          f"{', '.join(failed) or 'none'} | {'yes' if met else 'no'} |")
    w("")
    w("The Estimator's two modes on the same logs (issue 14): the decoupled filters above, and the coupled "
      "mode (`[estimator] filter = \"coupled\"`, the same settings otherwise, the navigation frame at PX4's "
      "local origin, the GPS antenna's lever arm from the log's EKF2 parameters), which navigates from the "
      f"first GPS fix. Goal: attitude within {GOAL_COUPLED_ATTITUDE_RMS_DEG} deg RMS of PX4's EKF2 (of "
      "ground truth in a SITL log), no reset. Attitude / tilt / heading RMS [deg]:")
    w("")
    w("| log | against | decoupled | coupled | coupled horizontal RMS [m] | coupled GPS | coupled resets "
      "(att./transl./re-init.) | met |")
    w("|---|---|---|---|---|---|---|---|")
    for r in results:
        if "error" in r:
            continue
        cp = r.get("coupled") or {"error": "not run"}
        key, against = judged_against(r)
        if "error" in cp:
            w(f"| `{r['log']}` | {against} | {cell(r[key])} | {cp['error']} | | | | |")
            continue
        a, c = cp[key], cp.get("counts", {})
        resets = [c.get(k) for k in ("attitude_resets", "translation_resets", "reinitialisations")]
        met = a["attitude_deg"]["rms"] <= GOAL_COUPLED_ATTITUDE_RMS_DEG and sum(x or 0 for x in resets) == 0
        w(f"| `{r['log']}` | {against} | {cell(r[key])} | {cell(a)} | {fmt(a.get('horizontal_m', {}).get('rms'))} | "
          f"{counts_cell(c, 'gps')} | {'/'.join('-' if x is None else str(x) for x in resets)} | "
          f"{'yes' if met else 'no'} |")
    w("")
    w("## What the logs say")
    w("")
    for r in results:
        for note in findings(r):
            w(f"- `{r['log']}`: {note}")
    w("")
    w("## Sensors and health")
    w("")
    w("The magnetometer's field seen through the reference's attitude (median strength and dip, and "
      "the dip's 5-95 % spread) against the World Magnetic Model's at the log's place, where it has a GPS "
      "fix: a field far from the model's is disturbed or mis-calibrated, and no heading from it can agree "
      "with an estimator that learns the field (EKF2 has field and bias states, heliest none).")
    w("")
    w("| log | IMU | tilt (accelerometer) | heading (magnetometer) | GPS | declination | field: strength, dip "
      "(spread) |")
    w("|---|---|---|---|---|---|---|")
    for r in results:
        if "error" in r:
            continue
        c = r.get("counts", {})
        d, src = r["declination"]
        w(f"| `{r['log']}` | {counts_cell(c, 'imu')} | {counts_cell(c, 'inclinometers')} | "
          f"{counts_cell(c, 'compass')} | {counts_cell(c, 'gps')} | {d:.2f} deg: {src} | {field_cell(r.get('field'))} |")
    w("")
    w("## Per log")
    for r in results:
        w("")
        w(f"### {r['log']}")
        w("")
        if "error" in r:
            w(f"Not run: {r['error']}")
            continue
        if "figure" in r:
            w(f"![{r['log']}]({r['figure']})")
            w("")
        def summary(stderr):
            w("```")
            for line in stderr.strip().splitlines():
                w(line.replace(r["work_dir"] + os.sep, ""))  # the scratch folder is no part of the result
            w("```")

        w("heliest-run's own summary:")
        w("")
        summary(r["run_stderr"])
        cp = r.get("coupled") or {}
        if cp.get("run_stderr"):
            w("")
            w(f"The coupled mode's (lever arm {', '.join(f'{x:.3f}' for x in cp['lever_arm'])} m: "
              f"{cp['lever_arm_from']}):")
            w("")
            summary(cp["run_stderr"])
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


if __name__ == "__main__":
    sys.exit(main())
