#!/usr/bin/python3
"""Writes docs/manoeuvres.md from the Monte Carlo runs of tools/make-manoeuvres: the decoupled mode
(the paper's two filters) and the coupled mode (the GPS-aided inertial filter) side by side in the
coordinated turn, the quick stop and the paper's own scenario, and the goals of issue 14.

usage:
  make_manoeuvres.py report RESULT_DIR REPORT_MD COMMIT
  make_manoeuvres.py check RESULT_DIR    exit 1 when a goal is missed

RESULT_DIR holds CASE.json (heliest-results --json) for every case of CASES and cases.json (the
command line of each, written by tools/make-manoeuvres).
"""
import datetime
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_report as mr  # noqa: E402  (the one table and number format of the reports)

# (case, scenario, tilt sensor, mode): the order of the tables' rows.
CASES = [
    ("turn-paper-decoupled", "turn", "paper", "decoupled"),
    ("turn-paper-coupled", "turn", "paper", "coupled"),
    ("turn-pendulous-decoupled", "turn", "pendulous", "decoupled"),
    ("turn-pendulous-coupled", "turn", "pendulous", "coupled"),
    ("dash-paper-decoupled", "dash", "paper", "decoupled"),
    ("dash-paper-coupled", "dash", "paper", "coupled"),
    ("dash-pendulous-decoupled", "dash", "pendulous", "decoupled"),
    ("dash-pendulous-coupled", "dash", "pendulous", "coupled"),
    ("paper-decoupled", "paper", "paper", "decoupled"),
    ("paper-coupled", "paper", "paper", "coupled"),
    ("paper-coupled-tilt", "paper", "paper", "coupled + tilt aid"),
    ("paper-gpsvel-decoupled", "paper-gpsvel", "paper", "decoupled"),
    ("paper-gpsvel-coupled", "paper-gpsvel", "paper", "coupled"),
    ("paper-gpsvel-coupled-tilt", "paper-gpsvel", "paper", "coupled + tilt aid"),
]
TILT = {"paper": "the paper's (true roll and pitch + noise)",
        "pendulous": "pendulous (the direction of the specific force + noise)"}
# The NEES each mode's filters are judged by (monte_carlo.cpp names).
NEES = {"decoupled": ["nees.attitude6", "nees.attitude3", "nees.translation6"],
        "coupled": ["nees.coupled15", "nees.coupled_attitude3", "nees.coupled_nav6"]}
NEES["coupled + tilt aid"] = NEES["coupled"]
ATT = ("phi", "theta", "psi")


def load(result_dir):
    d = Path(result_dir)
    runs, missing = {}, []
    for case, *_ in CASES:
        p = d / f"{case}.json"
        if not p.exists():
            missing.append(case)
            continue
        mc = json.loads(p.read_text())
        bad = mr.non_finite(mc.get("feedback", []), "feedback")
        if bad:
            sys.exit(f"make_manoeuvres: {p.name}: {len(bad)} statistics are not finite: " + ", ".join(bad[:10]))
        est = mr.feedback(mc, "estimator")
        if est is None or est["runs"] == 0:
            sys.exit(f"make_manoeuvres: {p.name}: no run of the filters in the loop completed")
        runs[case] = mc
    if missing:
        sys.exit("make_manoeuvres: missing results: " + ", ".join(missing))
    cmds = json.loads((d / "cases.json").read_text()) if (d / "cases.json").exists() else {}
    return runs, cmds


def est(mc):
    return mr.feedback(mc, "estimator")


def metric(mc, name):
    return est(mc)["metrics"][name]


def norm_rms(mc, group, q):
    """The RMS of the error's norm: sqrt of the sum over the axes of the mean squared RMS."""
    return math.sqrt(sum(metric(mc, f"{group}.{q}.rms.{a}")["mean"] ** 2 for a in mr.AXES[q]))


def accuracy_rows(runs, scenario):
    rows = []
    for case, sc, tilt, mode in CASES:
        if sc != scenario:
            continue
        mc = runs[case]
        att = [f"{mr.fmt(metric(mc, f'filter.attitude.rms.{a}')['mean'])} ± {mr.sig(metric(mc, f'filter.attitude.rms.{a}')['sd'])}"
               for a in ATT]
        worst = max(metric(mc, f"filter.attitude.max.{a}")["mean"] for a in ATT)
        rows.append([mode, tilt, *att, mr.fmt(worst), mr.fmt(norm_rms(mc, "filter", "velocity")),
                     mr.fmt(norm_rms(mc, "filter", "position")), f"{est(mc)['runs']}/{len(mc['seeds'])}"])
    return rows


def consistency_rows(runs, scenario):
    rows = []
    for case, sc, tilt, mode in CASES:
        if sc != scenario:
            continue
        for name in NEES[mode]:
            c = est(runs[case])["consistency"][name]
            rows.append([mode, tilt, f"`{name}`", c["dof"], mr.fmt(c["average"], 3),
                         f"[{mr.fmt(c['lower999'], 3)}, {mr.fmt(c['upper999'], 3)}]",
                         "inside" if c["inside999"] else "**outside**", c["samples"]])
    return rows


def tilt_rows(runs, scenario):
    """What the tilt sensors read: the held latest inclinometer sample against the true roll and pitch,
    in the coupled mode's runs (the manoeuvre as flown: with the decoupled mode in the loop and a
    pendulous sensor the aircraft does not fly it)."""
    rows = []
    for tilt in ("paper", "pendulous"):
        mc = runs[f"{scenario}-{tilt}-coupled"]
        rows.append([TILT[tilt]] + [mr.fmt(metric(mc, f"raw.attitude.rms.{a}")["mean"]) for a in ("phi", "theta")]
                    + [mr.fmt(metric(mc, f"raw.attitude.max.{a}")["mean"]) for a in ("phi", "theta")])
    return rows


def goal_checks(runs):
    """(what, value, limit, passed) for the goals of issue 14 that the simulator can judge."""
    checks = []
    for tilt in ("paper", "pendulous"):
        mc = runs[f"turn-{tilt}-coupled"]
        for a in ATT:
            m = metric(mc, f"filter.attitude.rms.{a}")
            checks.append((f"turn, {tilt} tilt sensor: coupled attitude RMS {a} (mean over seeds) [deg] below",
                           m["mean"], 0.1, m["mean"] < 0.1))
        for name in NEES["coupled"]:
            c = est(mc)["consistency"][name]
            checks.append((f"turn, {tilt} tilt sensor: {name} inside [{mr.fmt(c['lower999'], 3)}, "
                           f"{mr.fmt(c['upper999'], 3)}] (99.9 %)", c["average"], c["dof"], bool(c["inside999"])))
    for sc in ("paper", "paper-gpsvel"):
        d = sum(metric(runs[f"{sc}-decoupled"], f"filter.attitude.rms.{a}")["mean"] for a in ATT)
        # The coupled mode with the sensors the decoupled filters have (the paper's inclinometers as
        # its tilt aid); without them it is shown in the table above.
        c = sum(metric(runs[f"{sc}-coupled-tilt"], f"filter.attitude.rms.{a}")["mean"] for a in ATT)
        checks.append((f"{sc}: coupled (tilt aid) / decoupled attitude RMS (sum of axes) at most", c / d, 1.0,
                       c <= d))
    return checks


def report(result_dir, report_md, commit):
    runs, cmds = load(result_dir)
    first = runs[CASES[0][0]]
    seeds = first["seeds"]
    cols_acc = ["mode", "tilt sensor", "attitude RMS phi [deg]", "theta", "psi", "worst max [deg]",
                "velocity RMS [m/s]", "position RMS [m]", "runs"]
    cols_nees = ["mode", "tilt sensor", "statistic", "dof", "average", "99.9 % bounds", "", "runs"]
    out = ["# Manoeuvres: the decoupled and the coupled mode\n",
           f"<!-- Generated by tools/make-manoeuvres from commit {commit}; do not edit by hand. -->\n",
           f"Generated by `tools/make-manoeuvres` from commit `{commit}` on "
           f"{datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}. Every number below "
           "comes from that run.\n",
           "The Estimator's two modes (`[estimator] filter`, docs/estimator.md \"Two modes\") in the A109 "
           "simulator, filters in the loop (feedback `estimator`), "
           f"{len(seeds)} seeds each ({seeds[0]}..{seeds[-1]}), the same seeds for every case. `decoupled`: the "
           "paper's attitude filter (gyros aided by inclinometers and compass) and translational filter (GPS "
           "position, and velocity where the fixes have it). `coupled`: one 15-state GPS-aided inertial filter (docs/ins.md) aided by GPS and the "
           "compass, the inclinometers unused (`tilt_aid` off, the default). Two tilt sensors: the paper's "
           "model, which reads the true roll and pitch whatever the motion, and a pendulous one, which reads "
           "the direction of the specific force as a real inclinometer (or roll and pitch taken from an "
           "accelerometer) does. Errors are estimate - truth at the 100 Hz log instants from each case's "
           "settle time on; RMS per run, then mean ± standard deviation over the seeds (velocity and "
           "position: the norm of the three axes' mean RMS). NEES: the mean over the seeds of each run's "
           "time average, with the two-sided 99.9 % chi-square bounds for that many runs.\n",
           "## Cases\n"]
    rows = [[f"`{case}`", f"`heliest-results {cmds.get(case, '?')}`"] for case, *_ in CASES]
    out.append(mr.table(["case", "command"], rows, ["---", "---"]))
    sections = [("turn", "Coordinated turn",
                 "Hover, speed up north at 1 m/s^2 to 20 m/s, then a coordinated turn at 30 deg of bank (its "
                 "rate rolled in over 3 s) for the rest of the run; errors from the turn's start on. In the "
                 "turn the specific force is tilted from the vertical by the bank: a pendulous inclinometer "
                 "reads the bank as level."),
                ("dash", "Speed-up and quick stop",
                 "Hover, speed up north at 1 m/s^2 to 20 m/s, cruise, stop at 4 m/s^2 (about 22 deg nose "
                 "up), hover; errors from the start of the speed-up."),
                ("paper", "The paper's scenario",
                 "The paper's step (theta 20, phi -30 deg) after a 200 s hover, its sensors (1 Hz GPS "
                 "position, no velocity), errors from t = 100 s, as docs/results.md. The paper's "
                 "inclinometers read the true roll and pitch whatever the motion, so here they are the "
                 "better tilt reference: the coupled mode is shown without them (its default) and with "
                 "them as its tilt aid (`--tilt-aid`)."),
                ("paper-gpsvel", "The paper's scenario with GPS velocity",
                 "The same with the fixes carrying velocity (0.05 m/s per axis), as the C-MIGITS's own "
                 "receiver gives it.")]
    for key, title, text in sections:
        out.append(f"## {title}\n")
        out.append(text + "\n")
        out.append(mr.table(cols_acc, accuracy_rows(runs, key), ["---", "---"] + ["---:"] * 7))
        for case, sc, *_ in CASES:
            e = est(runs[case]) if sc == key else None
            if e and e["failed"]:
                out.append(f"\n`{case}`: {e['failed']} of {e['runs'] + e['failed']} runs did not complete (the "
                           f"filters in the loop flew the aircraft out of the model's range), e.g. "
                           f"{e['failures'][0]}; the figures are of the others.\n")
        out.append("\nConsistency:\n")
        out.append(mr.table(cols_nees, consistency_rows(runs, key), ["---", "---", "---", "---:", "---:", "---", "---", "---:"]))
        if key in ("turn", "dash"):
            out.append("\nWhat the decoupled mode's tilt sensors read: the held latest inclinometer sample "
                       "against the true roll and pitch, over the manoeuvre as the coupled mode's runs flew it "
                       "(with the decoupled mode and a pendulous sensor in the loop the aircraft does not fly "
                       "it: the rows above):\n")
            out.append(mr.table(["tilt sensor", "roll error RMS [deg]", "pitch error RMS [deg]",
                                 "roll error max [deg]", "pitch error max [deg]"], tilt_rows(runs, key)))
    out.append("## Goals (issue 14)\n")
    checks = goal_checks(runs)
    out.append(mr.table(["goal", "value", "limit", ""],
                        [[w, mr.fmt(v), mr.fmt(lim), "met" if ok else "**missed**"] for w, v, lim, ok in checks],
                        ["---", "---:", "---:", "---"]))
    out.append("\nThe real logs (the third goal) are in docs/real-data.md.\n")
    out.append("## Regenerating\n")
    out.append("`tools/make-manoeuvres` (about 2 minutes on two cores); it refuses a work tree with "
               "uncommitted changes (`--allow-dirty` marks the document instead).\n")
    Path(report_md).write_text("\n".join(out))
    return checks


def main(argv):
    if len(argv) == 5 and argv[1] == "report":
        checks = report(argv[2], argv[3], argv[4])
    elif len(argv) == 3 and argv[1] == "check":
        checks = goal_checks(load(argv[2])[0])
    else:
        sys.exit(__doc__)
    missed = [c for c in checks if not c[3]]
    for w, v, lim, ok in checks:
        print(f"{'met   ' if ok else 'MISSED'} {w} {v:.4g} (limit {lim:g})")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
