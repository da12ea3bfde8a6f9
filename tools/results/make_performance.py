#!/usr/bin/python3
"""Writes docs/performance.md from Google Benchmark JSON files (tools/make-performance).

usage: make_performance.py JSON_DIR OUT_MD MACHINE COMPILER COMMIT [NOTES_MD]
One row per benchmark: the median over the repetitions of CPU and wall time per iteration, and the
benchmark's counters (rates per CPU second, e.g. the simulator's real-time factor "rtf"). Then issue
15's per-IMU-sample workload side by side: heliest's rows of it (bench_attitude's Workload,
bench_estimator's kMix steps) and the peers' figures of JSON_DIR/peers/timing.json
(tools/heliest_tools/peer_timing.py), each with its ratio to AttitudeFilter<double>'s.
"""
import datetime
import json
import sys
from pathlib import Path

SCALE = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
PROGRAMS = {
    "bench_attitude": "attitude filter (tests/bench/bench_attitude.cpp)",
    "bench_estimator": "Estimator step (tests/bench/bench_estimator.cpp)",
    "bench_ins": "coupled inertial filter (tests/bench/bench_ins.cpp)",
    "heliest_can_bench": "CAN codec and logs (tests/can/bench_can.cpp)",
    "heliest_sim_bench": "simulator (sim/bench/bench_sim.cpp)",
}


def duration(ns):
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.2f} us"
    return f"{ns:.1f} ns"


def rate(v):
    for unit, s in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if abs(v) >= s:
            return f"{v / s:.3g} {unit}"
    return f"{v:.4g}"


# heliest's rows of the workload table: (program, run name, what it is).
WORKLOAD = (
    ("bench_attitude", "Workload<double>", "heliest AttitudeFilter<double>"),
    ("bench_attitude", "Workload<float>", "heliest AttitudeFilter<float>"),
    ("bench_estimator", "Step<double, kMix, FilterMode::decoupled>", "heliest Estimator<double>, decoupled"),
    ("bench_estimator", "Step<float, kMix, FilterMode::decoupled>", "heliest Estimator<float>, decoupled"),
    ("bench_estimator", "Step<double, kMix, FilterMode::coupled>", "heliest Estimator<double>, coupled"),
    ("bench_estimator", "Step<float, kMix, FilterMode::coupled>", "heliest Estimator<float>, coupled"),
)
WORKLOAD_WORK = {
    "bench_attitude": "propagate per sample; inclinometer and compass updates at 10 Hz",
    "bench_estimator": "step() per sample: attitude and translation filters; attitude sensors at 10 Hz, "
                       "GPS at 1 Hz (20 ms late)",
}


def workload_table(medians, peers, machine):
    """The markdown of the side-by-side table: heliest's CPU times per IMU sample (medians of the
    Google Benchmark repetitions, medians[(program, run name)] in ns) and the peers' (peers: the
    peer_timing.py JSON, or None when it did not run)."""
    rows = [(label, WORKLOAD_WORK[prog], medians[(prog, name)], f"`{prog}` `{name}`")
            for prog, name, label in WORKLOAD if (prog, name) in medians]
    for prog, name, _ in WORKLOAD:
        if (prog, name) not in medians:
            print(f"make_performance.py: no benchmark {name} in {prog}: its row of the workload table is left out",
                  file=sys.stderr)
    if peers:
        rows += [(p["name"], f"`{p['call']}`; given: {p['given']}", p["cpu_ns_per_sample"], "peer_timing.py")
                 for p in peers["peers"]]
    ref = medians.get(WORKLOAD[0][:2])
    out = ["\n## The per-IMU-sample workload, heliest and its peers, one run\n"]
    text = ("Issue 15's workload: 100 Hz IMU samples, 10 Hz inclinometers and compass (or magnetometer), "
            "1 Hz GPS for the Estimator; a level hover turning at 0.05 rad/s in yaw. CPU time per IMU sample; "
            "heliest's from the Google Benchmark programs above (median of 3 repetitions), ")
    if peers:
        v = peers["versions"]
        text += (f"the peers' from `tools/heliest_tools/peer_timing.py` (the same hover, {peers['samples']} samples, with a "
                 "little seeded white noise that heliest's benchmarks do not have: exact samples hold Fusion at its "
                 "upside-down start; "
                 f"the median of {peers['runs']} runs of each peer over the whole record, each on a fresh filter; "
                 f"run {peers['date']}; Python {peers['python']}, vqf {v['vqf']}, imufusion {v['imufusion']}, "
                 "the packages' own builds; Fusion (C): Fusion's C sources from that imufusion's source "
                 "distribution, compiled at -O3 with `tools/results/fusion_timing.c`, when present). The Python-loop rows are upper bounds dominated by the "
                 "interpreter (they also include the vectorised conversion of the estimates to NED, "
                 f"{peers['conversion_ns_per_sample']:.0f} ns per sample); the VQF loop beside VQF's batch call "
                 "shows the interpreter's share. ")
    else:
        text += "the peers' not measured (no Python with vqf and imufusion: tools/setup test makes BUILD/venv). "
    text += f"Machine: {machine}. Ratio: to heliest AttitudeFilter<double>'s time."
    out += [text + "\n", "| filter | per IMU sample | CPU time per sample | ratio | source |", "|---|---|---:|---:|---|"]
    for label, work, ns, src in rows:
        ratio = f"{ns / ref:.2f}" if ref else "n/a"
        out.append(f"| {label} | {work} | {duration(ns)} | {ratio} | {src} |")
    return out


def main(argv):
    if len(argv) < 6:
        sys.exit(__doc__)
    json_dir, out_md, machine, compiler, commit = Path(argv[1]), Path(argv[2]), argv[3], argv[4], argv[5]
    notes = Path(argv[6]).read_text() if len(argv) > 6 else ""
    rows, date, build_type, medians = [], "", "", {}
    for path in sorted(json_dir.glob("*.json")):
        data = json.loads(path.read_text())
        ctx = data.get("context", {})
        date = date or ctx.get("date", "")
        build_type = build_type or ctx.get("library_build_type", "")
        program = path.stem
        for b in data["benchmarks"]:
            if b.get("aggregate_name", "median") != "median" or b.get("error_occurred"):
                continue
            unit = SCALE[b.get("time_unit", "ns")]
            counters = {k: v for k, v in b.items() if k not in {
                "name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
                "threads", "aggregate_name", "aggregate_unit", "iterations", "real_time", "cpu_time", "time_unit",
                "repetition_index"} and isinstance(v, (int, float))}
            extra = ", ".join(f"{k} {rate(v)}/s" if k.endswith("per_second") else f"{k} {rate(v)}" for k, v in counters.items())
            medians[(program, b["run_name"])] = b["cpu_time"] * unit
            rows.append([PROGRAMS.get(program, program), f"`{b['run_name']}`", duration(b["cpu_time"] * unit),
                         duration(b["real_time"] * unit), extra])
    out = ["# Performance\n",
           f"<!-- Generated by tools/make-performance from commit {commit}; do not edit by hand. -->\n",
           f"Generated by `tools/make-performance` on {datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} "
           f"from commit `{commit}` (benchmark run started {date}).\n",
           f"Machine: {machine}. Compiler: {compiler}; CMake build type Release (`-O3`, no `-march`); "
           f"(Google Benchmark reports its own library, Debian's package, as a {build_type or 'unknown'} build; the "
           "programs measured are Release). Every figure is the median of 3 "
           "repetitions, per iteration; counters are per CPU second (the simulator's `rtf`: simulated seconds "
           "per CPU second). The machine is shared with other jobs, so wall time can exceed CPU time. No test "
           "asserts a time.\n",
           "| program | benchmark | CPU time | wall time | counters |",
           "|---|---|---:|---:|---|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    peers_json = json_dir / "peers" / "timing.json"
    out += workload_table(medians, json.loads(peers_json.read_text()) if peers_json.exists() else None, machine)
    if notes:
        out.append("\n" + notes.rstrip() + "\n")
    out_md.write_text("\n".join(out) + "\n")
    print(f"wrote {out_md} ({len(rows)} benchmarks)")


if __name__ == "__main__":
    main(sys.argv)
