#!/usr/bin/python3
"""Writes the results report (Markdown) from the result files of tools/make-report, and checks the
numbers against the paper's goals.

usage:
  make_report.py report RESULT_DIR REPORT_MD FIGURE_DIR COMMIT [SECTIONS_DIR]
  make_report.py check RESULT_DIR     exit 1 when a goal is missed (the reduced-report test)

RESULT_DIR holds monte-carlo.json (heliest-results --json), long-run.json and the figures
(plot_results.py). FIGURE_DIR: where the report's figures are copied (linked relative to REPORT_MD).

Contributed sections: every SECTIONS_DIR/*.json (default RESULT_DIR/sections) becomes a section of
the report, in file-name order. A section file is a JSON object:
  {"title": "Soak run", "text": "Markdown paragraphs ...",
   "tables": [{"caption": "...", "columns": ["a", "b"], "rows": [["1", "2"], ...]}],
   "figures": [{"file": "path/to/figure.png", "caption": "..."}]}
("text", "tables" and "figures" are each optional; figure paths are relative to the section file and
copied next to the report's figures). A malformed section file fails the report with its name.
"""
import datetime
import json
import math
import shutil
import sys
from pathlib import Path

GOAL = {"attitude": 0.1, "position": 0.1, "velocity": 0.1}  # the paper's noise figures: deg, m, m/s
AXES = {"attitude": ("phi", "theta", "psi"), "gyro_bias": ("p", "q", "r"),
        "position": ("north", "east", "down"), "velocity": ("vn", "ve", "vd")}
UNITS = {"attitude": "deg", "gyro_bias": "deg/s", "position": "m", "velocity": "m/s"}
SOURCES = {"filter": "filters", "dead_reckoning": "dead reckoning", "raw": "raw measurements"}


def chi2_quantile(p, k):
    """Wilson-Hilferty approximation of the chi-square quantile (good to 1e-3 relative for k >= 30)."""
    # Inverse normal CDF by bisection on erf (no SciPy needed).
    lo, hi = -10.0, 10.0
    for _ in range(200):
        mid = (lo + hi) / 2
        if 0.5 * (1 + math.erf(mid / math.sqrt(2))) < p:
            lo = mid
        else:
            hi = mid
    z = (lo + hi) / 2
    return k * (1 - 2 / (9 * k) + z * math.sqrt(2 / (9 * k))) ** 3


def non_finite(value, path=""):
    """Paths of the null (heliest-results' non-finite), NaN or infinite numbers in a JSON value."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return [path or "(top)"]
    if isinstance(value, dict):
        return [p for k, v in value.items() for p in non_finite(v, f"{path}.{k}" if path else k)]
    if isinstance(value, list):
        return [p for i, v in enumerate(value) for p in non_finite(v, f"{path}[{i}]")]
    return []


def load(result_dir):
    d = Path(result_dir)
    mc = json.loads((d / "monte-carlo.json").read_text())
    lr = json.loads((d / "long-run.json").read_text()) if (d / "long-run.json").exists() else None
    # A NaN statistic is a run gone wrong, never a small error: refuse it loudly.
    bad = non_finite(mc.get("feedback", []), "feedback") + (non_finite(lr, "long-run") if lr is not None else [])
    if bad:
        sys.exit(f"make_report: {len(bad)} statistics are not finite: " + ", ".join(bad[:10]))
    return mc, lr


def feedback(mc, name):
    for f in mc["feedback"]:
        if f["source"] == name:
            return f
    return None


def goal_checks(mc, lr):
    """(what, value, limit, passed) for every goal; margins so that a regression, not chance, fails."""
    checks = []
    est = feedback(mc, "estimator")
    if est is None:
        return [("estimator feedback was run", 0, 1, False)]
    n = est["runs"]
    checks.append(("runs that completed (estimator feedback)", n, len(mc["seeds"]), est["failed"] == 0))
    m = est["metrics"]
    for q, limit in GOAL.items():
        for axis in AXES[q]:
            s = m[f"filter.{q}.rms.{axis}"]
            upper = s["mean"] + 2 * s["sd"] / math.sqrt(max(n, 1))  # ~97.5 % upper confidence of the mean
            checks.append((f"filter {q} RMS {axis}, mean + 2 sd/sqrt(N) [{UNITS[q]}] below", upper, limit,
                           upper < limit))
    for q in ("attitude", "position", "velocity"):
        f = sum(m[f"filter.{q}.rms.{a}"]["mean"] for a in AXES[q])
        d = sum(m[f"dead_reckoning.{q}.rms.{a}"]["mean"] for a in AXES[q])
        checks.append((f"dead reckoning / filter {q} RMS (sum of axes) above", d / f, 2.0, d > 2 * f))
    # Consistency: inside the two-sided 99.9 % chi-square interval (the report shows 95 %); with
    # nine statistics a 95 % test would fail a consistent filter one time in three.
    for name, c in est["consistency"].items():
        k = c["samples"]
        if k == 0:
            checks.append((f"{name}: samples", 0, 1, False))
            continue
        lo = chi2_quantile(0.0005, c["dof"] * k) / k
        hi = chi2_quantile(0.9995, c["dof"] * k) / k
        checks.append((f"{name} average in [{lo:.3f}, {hi:.3f}] (99.9 %)", c["average"], c["dof"], lo <= c["average"] <= hi))
    if lr:
        w = lr["windows"]
        worst = max(x["filter.attitude_deg.rms"] for x in w[1:] or w)
        checks.append(("long run: filter attitude error RMS per window after the first, worst [deg] below", worst, 0.15, worst < 0.15))
        worst_p = max(x["filter.position_m.rms"] for x in w)
        checks.append(("long run: filter position error norm RMS per window, worst [m] below", worst_p, 0.15, worst_p < 0.15))
        first, last = w[0]["dead_reckoning.position_m.rms"], w[-1]["dead_reckoning.position_m.rms"]
        checks.append(("long run: dead-reckoning position RMS, last window / first window above", last / first, 2.0,
                       last > 2 * first))
    return checks


def fmt(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    a = abs(v)
    if a != 0 and (a >= 1e4 or a < 1e-3):
        return f"{v:.3g}"
    return f"{v:.{digits}f}" if a < 100 else f"{v:.1f}"


def sig(v):
    """A spread: two significant digits."""
    return f"{v:.2g}"


def table(columns, rows, align=None):
    align = align or ["---"] + ["---:"] * (len(columns) - 1)
    out = ["| " + " | ".join(columns) + " |", "|" + "|".join(align) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def accuracy_table(f, prefix=""):
    m = f["metrics"]
    rows = []
    for src, label in SOURCES.items():
        for q in ("attitude", "gyro_bias", "position", "velocity"):
            key = f"{prefix}{src}.{q}"
            if f"{key}.rms.{AXES[q][0]}" not in m:
                continue
            rms = [f"{fmt(m[f'{key}.rms.{a}']['mean'])} ± {sig(m[f'{key}.rms.{a}']['sd'])}" for a in AXES[q]]
            mx = [fmt(m[f"{key}.max.{a}"]["mean"]) for a in AXES[q]]
            rows.append([label, f"{q.replace('_', ' ')} [{UNITS[q]}] ({', '.join(AXES[q])})"] + rms + mx)
    return table(["source", "quantity (axes)", "RMS x", "RMS y", "RMS z", "max x", "max y", "max z"], rows,
                 ["---", "---"] + ["---:"] * 6)


def settings_table(s):
    rows = [[k, f"{v:g}" if isinstance(v, (int, float)) else v] for k, v in s.items()]
    return table(["setting", "value"], rows, ["---", "---"])


def section_from_file(path, fig_dir, md_dir):
    try:
        s = json.loads(path.read_text())
        title = s["title"]
    except (ValueError, KeyError) as e:
        sys.exit(f"make_report: section {path}: not a JSON object with a 'title' ({e})")
    out = [f"## {title}\n", f"(contributed by `{path.name}`)\n"]
    if s.get("text"):
        out.append(s["text"].rstrip() + "\n")
    for t in s.get("tables", []):
        if t.get("caption"):
            out.append(f"{t['caption']}\n")
        out.append(table(t["columns"], t["rows"]))
    for fig in s.get("figures", []):
        src = (path.parent / fig["file"]).resolve()
        if not src.exists():
            sys.exit(f"make_report: section {path}: figure {fig['file']} not found")
        dst = fig_dir / f"section-{path.stem}-{src.name}"
        shutil.copyfile(src, dst)
        out.append(f"![{fig.get('caption', '')}]({dst.relative_to(md_dir).as_posix()})\n\n*{fig.get('caption', '')}*\n")
    return "\n".join(out)


def report(result_dir, report_md, fig_dir, commit, sections_dir=None):
    result_dir, report_md, fig_dir = Path(result_dir), Path(report_md), Path(fig_dir)
    mc, lr = load(result_dir)
    fig_dir.mkdir(parents=True, exist_ok=True)
    md_dir = report_md.parent.resolve()
    fig_dir = fig_dir.resolve()

    def figure(name, caption):
        src = result_dir / name
        if not src.exists():
            return f"*({name} not made: matplotlib missing?)*\n"
        shutil.copyfile(src, fig_dir / f"results-{name}")
        return f"![{caption}]({(fig_dir / f'results-{name}').relative_to(md_dir).as_posix()})\n\n*{caption}*\n"

    s = mc["settings"]
    seeds = mc["seeds"]
    est = feedback(mc, "estimator")
    meta = json.loads((result_dir / "meta.json").read_text()) if (result_dir / "meta.json").exists() else {}
    out = []
    out.append("# Results: the paper's simulation, reproduced\n")
    out.append(f"<!-- Generated by tools/make-report from commit {commit}; do not edit by hand. -->\n")
    out.append(f"Generated by `tools/make-report` from commit `{commit}` on "
               f"{datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}"
               f"{' (machine: ' + meta['machine'] + ')' if meta.get('machine') else ''}. "
               "Every number and figure below comes from that run; regenerate with `tools/make-report`.\n")
    out.append("## Scenario and settings\n")
    out.append(
        f"The paper's commands (theta {fmt(s['theta_cmd_deg'], 0)} deg, phi {fmt(s['phi_cmd_deg'], 0)} deg, "
        f"psi {fmt(s['psi_cmd_deg'], 0)}, h {fmt(s['h_cmd_m'], 0)} m) as a smooth step over "
        f"{fmt(s['step_duration_s'], 1)} s starting at t = {fmt(s['step_start_s'], 1)} s, after a hover from "
        f"trim; the run ends at {fmt(s['duration_s'], 1)} s, {fmt(s['duration_s'] - s['step_start_s'], 1)} s "
        "after the step starts (the aircraft then flies back-left at about 20 m/s and the controller is near "
        "the end of collective: the manoeuvre cannot go on much longer). The hover is long so that the filter "
        "learns the gyro bias from its prior (0.5 deg/s per axis, the library's default) before it is judged: "
        f"errors and consistency are evaluated for t >= {fmt(s['settle_s'], 1)} s (and, separately, over the "
        "manoeuvre alone). The estimator is aligned from "
        f"`{s['alignment']}` ({'filters and dead reckoning start at the true state, as after a long ground alignment; the gyro bias is not given to them' if s['alignment'] == 'truth' else 'the first sensor samples'}). "
        "Sensor noise: the paper's figures. Settings, as `heliest-results` ran them:\n")
    out.append(settings_table(s))
    out.append(f"\nSeeds: {seeds[0]}..{seeds[-1]} ({len(seeds)} per feedback source), each feedback source "
               f"run with the same seeds; {mc['threads']} threads, {fmt(mc['wall_s'], 1)} s wall for the whole "
               "Monte Carlo. A seed fixes every noise stream, so each run is reproducible alone: "
               "`heliest-sim --seed N --feedback SRC` with the settings above.\n")
    if est:
        out.append(f"## Accuracy (filters in the loop: feedback `estimator`, {est['runs']} runs)\n")
        out.append(f"Error = estimate - truth at the 100 Hz log instants, t >= {fmt(s['settle_s'], 1)} s; per run the "
                   "RMS and the maximum of |error|, then the mean ± standard deviation of the RMS over the seeds and "
                   "the mean of the maxima. Raw measurements: what a controller fed raw sensors sees (the held "
                   "latest inclinometer, compass and GPS fix; velocity from the last two fixes). Dead reckoning "
                   "and raw sensors estimate no gyro bias: their bias error is the true bias.\n")
        out.append(accuracy_table(est))
        out.append("\nThe manoeuvre alone (from the step start to the end of the run):\n\n")
        out.append(accuracy_table(est, "manoeuvre."))
    out.append("\n## Closed-loop tracking per feedback source\n")
    out.append("Reference - truth of theta and phi from the step start to the end of the run (deg): mean ± sd of "
               "the per-run RMS, mean of the per-run maximum.\n")
    rows = []
    for f in mc["feedback"]:
        m = f["metrics"]
        if not m:
            rows.append([f["source"], f["runs"], "-", "-", "-", "-"])
            continue
        rows.append([f"`{f['source']}`", f["runs"],
                     f"{fmt(m['tracking.theta.rms.deg']['mean'])} ± {sig(m['tracking.theta.rms.deg']['sd'])}",
                     f"{fmt(m['tracking.phi.rms.deg']['mean'])} ± {sig(m['tracking.phi.rms.deg']['sd'])}",
                     fmt(m["tracking.theta.max.deg"]["mean"]), fmt(m["tracking.phi.max.deg"]["mean"])])
    out.append(table(["feedback", "runs", "theta RMS", "phi RMS", "theta max", "phi max"], rows))
    for f in mc["feedback"]:
        for why in f["failures"]:
            out.append(f"- `{f['source']}` failed: {why}\n")
    out.append("\n## Consistency\n")
    out.append("Time-averaged NEES of each filter (attitude: delta-theta and delta-b, 6 dof, and delta-theta alone, "
               "3 dof; translation: delta-r and delta-u, 6 dof) with the filters' full covariances, averaged over "
               "the N runs, against the two-sided 95 % chi-square interval chi2(dof N)/N (only runs count as "
               "independent); NIS of each sensor pooled over all M updates in the window, against chi2(dof M)/M "
               "(innovations of a consistent filter are white). Expected value: the dof.\n")
    rows = []
    for f in mc["feedback"]:
        for name, c in f["consistency"].items():
            rows.append([f"`{f['source']}`", name, c["dof"], fmt(c["average"], 3), f"[{fmt(c['lower'], 3)}, {fmt(c['upper'], 3)}]",
                         c["samples"], "inside" if c["inside"] else "**outside**"])
    out.append(table(["feedback", "statistic", "dof", "average", "95 % bounds", "N or M", ""], rows,
                     ["---", "---", "---:", "---:", "---:", "---:", "---"]))
    out.append("\n## Goals\n")
    out.append("The paper's noise figures promise attitude under 0.1 deg, position under 0.1 m and velocity under "
               "0.1 m/s RMS with 1 Hz GPS, dead reckoning visibly worse, every NEES inside its bounds. The same checks "
               "run in CI on a reduced report (test `results_reduced_report`); RMS goals use the upper 97.5 % "
               "confidence bound of the mean over seeds, consistency the 99.9 % interval.\n")
    rows = [[what, str(v) if isinstance(v, int) else fmt(float(v), 4), str(lim) if isinstance(lim, int) else fmt(float(lim), 3),
             "met" if ok else "**missed**"] for what, v, lim, ok in goal_checks(mc, lr)]
    out.append(table(["goal", "value", "limit (NEES/NIS: expected)", ""], rows, ["---", "---:", "---:", "---"]))
    variants = sorted(result_dir.glob("variant-*.json"))
    if variants:
        out.append("\n## Sensitivity to the settings\n")
        out.append("The same Monte Carlo (same seeds, filters in the loop) with one setting changed; the largest "
                   "per-axis RMS (mean over seeds), and the consistency averages with their 95 % bounds.\n")
        rows = []
        for p in variants:
            v = json.loads(p.read_text())
            f = feedback(v, "estimator")
            vs = v["settings"]
            what = (f"step at {vs['step_start_s']:g} s, errors from {vs['settle_s']:g} s, align {vs['alignment']}")
            if f is None or not f["metrics"]:
                rows.append([p.stem[len("variant-"):], what] + ["-"] * 6)
                continue
            m = f["metrics"]
            worst = {q: max(m[f"filter.{q}.rms.{a}"]["mean"] for a in AXES[q]) for q in GOAL}
            cons = []
            for name in ("nees.attitude6", "nees.attitude3", "nees.translation6"):
                c = f["consistency"][name]
                cons.append(f"{fmt(c['average'], 2)} [{fmt(c['lower'], 2)}, {fmt(c['upper'], 2)}]" + ("" if c["inside"] else " **outside**"))
            nis_in = sum(c["inside"] for n, c in f["consistency"].items() if n.startswith("nis."))
            rows.append([p.stem[len("variant-"):], what, fmt(worst["attitude"]), fmt(worst["position"]),
                         fmt(worst["velocity"])] + cons + [f"{nis_in} of 3"])
        out.append(table(["variant", "settings", "attitude [deg]", "position [m]", "velocity [m/s]",
                          "NEES attitude 6", "NEES attitude 3", "NEES translation 6", "NIS inside"], rows,
                         ["---", "---"] + ["---:"] * 7))
    caption_note = meta.get("caption", "")
    out.append("\n## Figures\n")
    out.append(f"From single runs of the scenario above ({caption_note}); the curves of Figures 2, 3 (top) and 5 "
               "show the last seconds of the hover and the manoeuvre, the error plots the whole run.\n")
    out.append(figure("fig2-baseline.png", "Figure 2: theta, phi, psi, h of the noise-free closed loop under the paper's commands"))
    out.append(figure("fig3-quaternion.png", "Figure 3: q4 real, filtered, measured (compass + inclinometers), dead-reckoned; errors in phi of the filter and of dead reckoning"))
    out.append(figure("fig4-translation.png", "Figure 4: error in position y and velocity v, filter against dead reckoning"))
    out.append(figure("fig5-feedback.png", "Figure 5: theta and phi with no noise, with noise and no filter, with the two Kalman filters in the loop, with dead-reckoned attitude in the loop"))
    if lr:
        out.append("\n## The long run\n")
        out.append(f"{fmt(lr['duration_s'] / 60, 1)} simulated minutes ({meta.get('long_run', '')}): the guidance outer "
                   "loop flies hover and cruise legs around a square with the filters in the loop; path "
                   f"{fmt(lr['path_length_m'] / 1000, 2)} km, top speed {fmt(lr['max_speed_mps'], 1)} m/s. The filters' "
                   "error stays bounded while dead reckoning's grows without bound, as section 5 argues: its attitude "
                   "follows the gyro's rate random walk, and every attitude error tilts gravity into its velocity.\n")
        out.append(figure("fig-long-run.png", "Long run: error norms of the filters and of dead reckoning against the truth, and the path"))
        rows = []
        for w in lr["windows"]:
            rows.append([f"{fmt(w['from_s'] / 60, 0)}-{fmt(w['to_s'] / 60, 0)} min",
                         fmt(w["filter.attitude_deg.rms"]), fmt(w["filter.position_m.rms"]), fmt(w["filter.velocity_mps.rms"]),
                         fmt(w["dead_reckoning.attitude_deg.rms"]), fmt(w["dead_reckoning.position_m.rms"]),
                         fmt(w["dead_reckoning.velocity_mps.rms"])])
        out.append(table(["window", "filter attitude [deg]", "filter position [m]", "filter velocity [m/s]",
                          "DR attitude [deg]", "DR position [m]", "DR velocity [m/s]"], rows))
        out.append("\nRMS of the error norms per window (1 Hz samples); a norm over three axes is about 1.7 times the "
                   "per-axis RMS of the tables above.\n")
    sections = Path(sections_dir) if sections_dir else result_dir / "sections"
    if sections.is_dir():
        for p in sorted(sections.glob("*.json")):
            out.append("\n" + section_from_file(p, fig_dir, md_dir))
    out.append("\n## Regenerating\n")
    out.append("`tools/make-report` (about a minute or two on two cores): builds `heliest-sim` and `heliest-results`, "
               "runs the Monte Carlo, the figure runs and the long run into `out/report/`, plots, and writes this file "
               "and `docs/figures/results-*.png`. `tools/make-report --quick` makes a reduced report in "
               "`out/report-quick/` (what the CI test checks). Other tools add a section by writing a JSON file into "
               "`out/report/sections/` before the report is made (format: `tools/results/make_report.py`).\n")
    report_md.parent.mkdir(parents=True, exist_ok=True)
    report_md.write_text("\n".join(out))
    print(f"wrote {report_md}")


def check(result_dir):
    mc, lr = load(result_dir)
    failed = 0
    for what, v, lim, ok in goal_checks(mc, lr):
        print(f"{'ok    ' if ok else 'FAILED'} {what}: {v:.4g} (limit {lim:.4g})")
        failed += not ok
    return 1 if failed else 0


def main(argv):
    if len(argv) >= 6 and argv[1] == "report":
        report(argv[2], argv[3], argv[4], argv[5], argv[6] if len(argv) > 6 else None)
    elif len(argv) == 3 and argv[1] == "check":
        sys.exit(check(argv[2]))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
