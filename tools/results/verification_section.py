#!/usr/bin/python3
"""The paper's verification as a report section and as its own page (tools/make-verification).

usage:
  verification_section.py COMBINATIONS_JSON FIGURE_RUN_DIR SECTION_JSON PAGE_MD PAGE_FIGURE_DIR COMMIT COMMAND

COMBINATIONS_JSON: heliest-results --combinations --json. FIGURE_RUN_DIR: plot_results.py's figures
of the X-Cell 60 (fig2-baseline.png ... fig5-feedback.png). SECTION_JSON: the section in the format
make_report.py reads (it copies the figures itself); PAGE_MD: the same section as a page, its figures
copied into PAGE_FIGURE_DIR as verification-*.png. COMMAND: the heliest-results command line, quoted
in the text.
"""
import json
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_report  # noqa: E402  (the report's table and number formats, its section renderer)

fmt, sig = make_report.fmt, make_report.sig
SOURCES = ("truth", "sensors", "estimator", "dead_reckoning")
NAMES = {"a109": "A109", "xcell60": "X-Cell 60", "io": "input-output linearisation", "lqr": "LQR"}
# The settings that may differ between the helicopters (the model and its steps) and those that do
# by construction (the controller); every other one must be the same, else both are shown.
PER_COMBINATION = {"helicopter", "controller", "theta_cmd_deg", "phi_cmd_deg"}
FIGURES = [("fig2-baseline.png", "Figure 2, X-Cell 60: theta, phi, psi, h of the noise-free closed loop"),
           ("fig3-quaternion.png", "Figure 3, X-Cell 60: q4 real, filtered, measured, dead-reckoned; errors in phi "
                                   "of the filter and of dead reckoning"),
           ("fig4-translation.png", "Figure 4, X-Cell 60: error in position y and velocity v, filter against dead "
                                    "reckoning"),
           ("fig5-feedback.png", "Figure 5, X-Cell 60: theta and phi with no noise, with noise and no filter, with the "
                                 "two Kalman filters in the loop, with dead-reckoned attitude in the loop")]


def label(c):
    return f"{NAMES[c['helicopter']]}, {NAMES[c['controller']]}"


def source(c, name):
    return make_report.feedback(c["monte_carlo"], name)


def triple(m, key, axes):
    return " / ".join(fmt(m[f"{key}.{a}"]["mean"]) for a in axes)


def build(doc, command):
    combos = doc["combinations"]
    goal = doc["tracking_ratio_goal"]
    first = combos[0]["monte_carlo"]
    s = first["settings"]
    shared = {k: v for k, v in s.items() if k not in PER_COMBINATION}
    differing = sorted({k for c in combos for k, v in c["monte_carlo"]["settings"].items()
                        if k not in PER_COMBINATION and shared.get(k) != v})
    seeds = first["seeds"]
    text = [
        f"The paper's Monte Carlo over both helicopters and both controllers: {len(combos)} combinations, each flown "
        f"with each of the four feedback sources (truth, raw sensors, the estimator, dead reckoning) over "
        f"{len(seeds)} seeds ({seeds[0]}..{seeds[-1]}, the same seeds for every combination and source). Made by "
        f"`{command}` (tools/make-verification). The scenario is the report's: a {fmt(s['step_start_s'], 0)} s hover, "
        f"then the smooth step over {fmt(s['step_duration_s'], 1)} s, the run ending "
        f"{fmt(s['duration_s'] - s['step_start_s'], 1)} s after the step starts; filters aligned from "
        f"`{s['alignment']}`, errors and NEES from t = {fmt(s['settle_s'], 0)} s, tracking from the step start.",
        "The A109 flies the paper's commands (theta 20, phi -30 deg); the X-Cell 60 flies theta "
        f"{fmt(combos[-1]['monte_carlo']['settings']['theta_cmd_deg'], 0)}, phi "
        f"{fmt(combos[-1]['monte_carlo']['settings']['phi_cmd_deg'], 0)} deg, because at the paper's steps it is "
        "10 m/s sideways after 2.8 s, where its tail rotor needs more than its 0.38 rad of pitch to hold the heading "
        "(docs/simulator.md): a manoeuvre scaled to what the vehicle can fly, not a setting chosen against the "
        "results.",
        "The estimator's settings are the same for every combination: matched to the simulated sensors, whose noise "
        "figures are the paper's for both helicopters (no X-Cell-specific sensor model; rotor vibration off). " +
        ("Every other setting is the same too (listed below)." if not differing else
         "These settings differ between combinations and are shown per combination: " + ", ".join(differing) + "."),
        f"Goals, judged per combination with the estimator in the loop: its tracking RMS (theta and phi, mean over "
        f"the seeds) within {fmt(goal, 0)}x of the truth feedback's, and every NEES average inside its two-sided "
        "99.9 % chi-square bounds (chi2(dof N)/N over the N runs). A failed run fails both goals.",
    ]
    rows = []
    missed = []
    for c in combos:
        g = c["goals"]
        t, e = source(c, "truth")["metrics"], source(c, "estimator")["metrics"]
        ratio = max(g["theta_ratio"], g["phi_ratio"])
        track = "met" if g["tracking_met"] else f"**missed** (x{fmt(ratio, 2)}, {fmt(ratio / goal, 2)} times the limit)"
        nees = "met" if g["nees_met"] else "**missed**: " + "; ".join(g["nees_outside"])
        if not g["tracking_met"]:
            missed.append(f"{label(c)}: the tracking ratio is {fmt(g['theta_ratio'], 2)} (theta) and "
                          f"{fmt(g['phi_ratio'], 2)} (phi) against {fmt(goal, 0)}: truth feedback tracks to "
                          f"{fmt(t['tracking.theta.rms.deg']['mean'])} / {fmt(t['tracking.phi.rms.deg']['mean'])} deg "
                          f"RMS, less than the filter's own attitude error (phi / theta RMS "
                          f"{triple(source(c, 'estimator')['metrics'], 'filter.attitude.rms', ('phi', 'theta'))} deg), "
                          f"so with the estimator in the loop the tracking error is that error: "
                          f"{fmt(e['tracking.theta.rms.deg']['mean'])} / {fmt(e['tracking.phi.rms.deg']['mean'])} deg.")
        if not g["nees_met"]:
            missed.append(f"{label(c)}: NEES outside the 99.9 % bounds: " + "; ".join(g["nees_outside"]) + ".")
        rows.append([label(c),
                     f"{fmt(t['tracking.theta.rms.deg']['mean'])} / {fmt(t['tracking.phi.rms.deg']['mean'])}",
                     f"{fmt(e['tracking.theta.rms.deg']['mean'])} / {fmt(e['tracking.phi.rms.deg']['mean'])}",
                     f"{fmt(g['theta_ratio'], 3)} / {fmt(g['phi_ratio'], 3)}", track, nees])
    if missed:
        text.append("Goals missed, and by how much (nothing was tuned to meet them):\n\n" +
                    "\n".join(f"- {m}" for m in missed))
    else:
        text.append("Every combination meets both goals.")
    tables = [{"caption": "Goals per combination (estimator feedback; tracking: theta / phi RMS from the step start, "
                          "deg, mean over the seeds).",
               "columns": ["combination", "tracking, truth fed back", "tracking, estimator", "ratio", "tracking goal",
                           "NEES goal"], "rows": rows}]
    rows = []
    for c in combos:
        m = source(c, "estimator")["metrics"]
        rows.append([label(c), triple(m, "filter.attitude.rms", ("phi", "theta", "psi")),
                     triple(m, "filter.gyro_bias.rms", ("p", "q", "r")),
                     triple(m, "filter.position.rms", ("north", "east", "down")),
                     triple(m, "filter.velocity.rms", ("vn", "ve", "vd")),
                     triple(m, "dead_reckoning.attitude.rms", ("phi", "theta", "psi"))])
    tables.append({"caption": "Accuracy of the filters with the estimator in the loop (RMS per run from the settle time, "
                              "mean over the seeds): attitude phi / theta / psi [deg], gyro bias p / q / r [deg/s], "
                              "position north / east / down [m], velocity [m/s]; dead reckoning's attitude beside it.",
                   "columns": ["combination", "attitude", "gyro bias", "position", "velocity",
                               "dead-reckoning attitude"], "rows": rows})
    rows = []
    for c in combos:
        for name in SOURCES:
            f = source(c, name)
            m = f["metrics"]
            if not m:
                rows.append([label(c), f"`{name}`", f["runs"], f["failed"], "-", "-"])
                continue
            rows.append([label(c), f"`{name}`", f["runs"], f["failed"],
                         f"{fmt(m['tracking.theta.rms.deg']['mean'])} ± {sig(m['tracking.theta.rms.deg']['sd'])} / "
                         f"{fmt(m['tracking.phi.rms.deg']['mean'])} ± {sig(m['tracking.phi.rms.deg']['sd'])}",
                         f"{fmt(m['tracking.theta.max.deg']['mean'])} / {fmt(m['tracking.phi.max.deg']['mean'])}"])
    tables.append({"caption": "Closed-loop tracking per feedback source: theta / phi, RMS (mean ± sd over the seeds) and "
                              "the mean of the per-run maximum [deg].",
                   "columns": ["combination", "feedback", "runs", "failed", "RMS", "max"], "rows": rows})
    rows = []
    for c in combos:
        for name in SOURCES:
            for stat, v in source(c, name)["consistency"].items():
                if not stat.startswith("nees."):
                    continue
                rows.append([label(c), f"`{name}`", stat, v["dof"], fmt(v["average"], 3),
                             f"[{fmt(v['lower999'], 3)}, {fmt(v['upper999'], 3)}]",
                             "inside" if v["inside999"] else "**outside**"])
    tables.append({"caption": "NEES per combination and feedback source (the estimator runs beside every source; the "
                              "goal is judged on `estimator`), against the 99.9 % bounds.",
                   "columns": ["combination", "feedback", "statistic", "dof", "average", "99.9 % bounds", ""],
                   "rows": rows})
    settings_rows = [[k, f"{v:g}" if isinstance(v, (int, float)) else v] for k, v in shared.items() if k not in differing]
    for k in differing:
        settings_rows.append([k, "; ".join(f"{label(c)}: {c['monte_carlo']['settings'][k]}" for c in combos)])
    tables.append({"caption": "Settings shared by every combination (as heliest-results ran them).",
                   "columns": ["setting", "value"], "rows": settings_rows})
    text.append("Figures 2-5 redrawn for the X-Cell 60 (seed 1, the paper's controller, its steps above), as the "
                "report draws them for the A109.")
    return {"title": "The paper's verification: both helicopters, both controllers", "text": "\n\n".join(text) + "\n",
            "tables": tables}


def main(argv):
    if len(argv) != 8:
        sys.exit(__doc__)
    combos, fig_runs, section, page, page_figs, commit, command = argv[1:]
    doc = json.loads(Path(combos).read_text())
    bad = make_report.non_finite(doc)
    if bad:
        sys.exit(f"verification_section: {len(bad)} statistics are not finite: " + ", ".join(bad[:10]))
    s = build(doc, command)
    section, page, page_figs = Path(section), Path(page), Path(page_figs)
    section.parent.mkdir(parents=True, exist_ok=True)
    figs = []
    for name, caption in FIGURES:
        src = Path(fig_runs) / name
        if not src.exists():
            sys.exit(f"verification_section: {src} not found")
        dst = section.parent / f"verification-{name}"
        shutil.copyfile(src, dst)
        figs.append({"file": dst.name, "caption": caption})
    s["figures"] = figs
    section.write_text(json.dumps(s, indent=1) + "\n")
    print(f"wrote {section}")
    # The page: the same section, rendered as the report renders it, its figures beside the report's.
    page_figs.mkdir(parents=True, exist_ok=True)
    body = make_report.section_from_file(section, page_figs.resolve(), page.parent.resolve())
    body = body.replace(f"(contributed by `{section.name}`)\n", "")
    page.write_text("# Verification: the paper's Monte Carlo for both helicopters and controllers\n\n"
                    f"<!-- Generated by tools/make-verification from commit {commit}; do not edit by hand. -->\n\n"
                    f"Generated by `tools/make-verification` from commit `{commit}`; every number and figure comes "
                    "from that run. The same section goes into the results report (docs/results.md) when "
                    "`tools/make-report` runs after it.\n\n" + body.split("\n", 1)[1].lstrip("\n"))
    print(f"wrote {page}")


if __name__ == "__main__":
    main(sys.argv)
