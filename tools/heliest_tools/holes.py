"""Holes in a log: per topic the sample count, the median rate, the samples missing (every interval
of 1.5 nominal periods or more, the nominal period being the median interval, counts
round(interval / nominal) - 1 missing samples: single dropped samples too) and the gaps (intervals
longer than GAP_FACTOR nominal periods) with the longest. Reported, never filled."""
import sys

import numpy as np

GAP_FACTOR = 3.0  # an interval longer than this many nominal periods is a gap


def topic_summary(name, t_us, gap_factor=GAP_FACTOR):
    t = np.asarray(t_us, dtype=np.int64)
    s = {"topic": name, "samples": int(t.size), "rate_hz": float("nan"), "span_s": 0.0,
         "gaps": 0, "longest_gap_s": 0.0, "missing_est": 0, "backwards": 0}
    if t.size < 2:
        return s
    dt = np.diff(t)
    s["backwards"] = int(np.count_nonzero(dt <= 0))
    pos = dt[dt > 0]
    if pos.size == 0:
        return s
    nominal = float(np.median(pos))
    s["rate_hz"] = 1e6 / nominal
    s["span_s"] = float(t[-1] - t[0]) * 1e-6
    gaps = pos[pos > gap_factor * nominal]
    s["gaps"] = int(gaps.size)
    if gaps.size:
        s["longest_gap_s"] = float(gaps.max()) * 1e-6
    late = pos[pos >= 1.5 * nominal]
    # samples a steady rate would have had in the late intervals
    s["missing_est"] = int(np.sum(np.round(late / nominal) - 1.0))
    return s


def format_summary(rows):
    head = f"{'topic':<40} {'samples':>8} {'rate Hz':>8} {'span s':>8} {'gaps':>5} {'longest s':>9} {'missing':>8}"
    lines = [head]
    for r in rows:
        lines.append(f"{r['topic']:<40} {r['samples']:>8} {r['rate_hz']:>8.1f} {r['span_s']:>8.2f} "
                     f"{r['gaps']:>5} {r['longest_gap_s']:>9.3f} {r['missing_est']:>8}")
    return "\n".join(lines)


def report_holes(rows, prog, stream=sys.stderr):
    for r in rows:
        if r["missing_est"] and not r["gaps"]:
            print(f"{prog}: warning: {r['topic']}: about {r['missing_est']} samples missing "
                  f"({100 * r['missing_est'] / (r['samples'] + r['missing_est']):.0f} %), none in a gap longer "
                  f"than {GAP_FACTOR:g} nominal periods (not filled)", file=stream)
        if r["gaps"]:
            print(f"{prog}: warning: {r['topic']}: {r['gaps']} gap(s) longer than {GAP_FACTOR:g} "
                  f"nominal periods ({1e3 / r['rate_hz']:.2f} ms), the longest {r['longest_gap_s']:.3f} s, "
                  f"about {r['missing_est']} samples missing in all (not filled)", file=stream)
        if r["backwards"]:
            print(f"{prog}: warning: {r['topic']}: {r['backwards']} time stamp(s) not increasing (dropped)",
                  file=stream)
