"""tools/heliest-allan CSV [--plot PNG] [--toml]: from a static IMU record (sensor CSV version 2,
imu or imu_rate rows) the overlapping Allan deviation of each gyro and accelerometer axis, the
fitted angle / velocity random walk N (slope -1/2, at tau = 1 s) and rate random walk K (slope
+1/2, at tau = 3 s), bias instability B, and a settings snippet with the paper's names:
[attitude] sigma_r (gyro N) and sigma_w (gyro K), [translation] sigma_q (accelerometer N).
Exit status: 0 done, 1 bad input."""
import argparse
import math
import sys

import numpy as np

from . import allan_fit
from .imu_series import select
from .sensor_csv import FormatError

PROG = "heliest-allan"
AXES = ("gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z")
MIN_CLUSTERS = 9  # the longest tau kept: n / m >= 9 (Allan deviation's relative error <= 25 %)


TAU_MIN_S = 0.2  # default shortest tau fitted


def cluster_sizes(n, mmin=1, per_decade=8):
    mmax = max(1, n // MIN_CLUSTERS)
    mmin = min(max(1, mmin), mmax)
    count = int(per_decade * math.log10(mmax / mmin)) + 2
    m = np.unique(np.round(np.logspace(math.log10(mmin), math.log10(mmax), count)).astype(int))
    return m[(m >= mmin) & (m <= mmax)]


def allan_deviation(x, period_s, m):
    """Overlapping Allan deviation of rate samples x at cluster sizes m (allantools.oadev)."""
    import allantools  # noqa: PLC0415
    taus, adev, _, _ = allantools.oadev(np.asarray(x, dtype=float), rate=1.0 / period_s, data_type="freq",
                                        taus=np.asarray(m) * period_s)
    return np.asarray(taus), np.asarray(adev)


def analyse(series, with_b=True, tau_min=TAU_MIN_S):
    """Per axis: taus, adev, the fit (N, B, K), its relative bounds, and whether K is identified.
    Only taus >= tau_min are fitted: an autopilot's IMU samples are low-pass filtered (PX4: a
    cut-off of some tens of Hz) and carry vibration, so the shortest taus are not white noise."""
    n = series.gyro.shape[0]
    m = cluster_sizes(n, int(math.ceil(tau_min / series.period_s - 1e-6)))
    out = {}
    for i, name in enumerate(AXES):
        x = series.gyro[:, i] if i < 3 else series.accel[:, i - 3]
        taus, adev = allan_deviation(x, series.period_s, m)
        mm = np.round(taus / series.period_s)
        f = allan_fit.fit(taus, adev ** 2, n, mm, with_b)
        b = allan_fit.rel_bound(taus, n, mm, f, with_b)
        # K is identified when its fitted value exceeds twice its own bound.
        k_ok = f["K"] > 0 and b["K"] < 0.5
        out[name] = {"taus": taus, "adev": adev, "fit": f, "bound": b, "k_identified": k_ok,
                     "k_upper": allan_fit.k_upper_bound(taus, adev, n, mm)}
    return out


def _fmt(x):
    return "%.4g" % x


def report(series, res, path):
    taus = res[AXES[0]]["taus"]
    lines = [f"{PROG}: {path}: {series.note}; tau fitted {taus[0]:.3g} .. {taus[-1]:.3g} s"]
    lines.append(f"{'axis':<8} {'N':>11} {'+-%':>5} {'K':>11} {'+-%':>5} {'B':>11}  units")
    for name in AXES:
        r = res[name]
        f, b = r["fit"], r["bound"]
        unit = "rad/s/sqrt(Hz), rad/s/sqrt(s), rad/s" if name.startswith("gyro") else \
            "m/s/sqrt(s), m/s^2/sqrt(s), m/s^2"
        k = _fmt(f["K"]) if r["k_identified"] else "<" + _fmt(r["k_upper"])
        kb = "%5.0f" % (100 * b["K"]) if r["k_identified"] else "    -"
        bb = _fmt(f["B"]) if f["B"] is not None else "-"
        lines.append(f"{name:<8} {_fmt(f['N']):>11} {100 * b['N']:5.1f} {k:>11} {kb} {bb:>11}  {unit}")
    lines.append("(+-%: an upper bound on the relative standard error; K '<x': not identified in so short a "
                 "record, x an upper bound)")
    return "\n".join(lines)


def toml_snippet(series, res, path):
    def worst(prefix, key):
        vals = [res[a]["fit"][key] for a in AXES if a.startswith(prefix)]
        return max(vals), vals

    sr, srs = worst("gyro", "N")
    ks = [res[a] for a in AXES if a.startswith("gyro")]
    identified = all(r["k_identified"] for r in ks)
    sw = max(r["fit"]["K"] for r in ks) if identified else max(r["k_upper"] for r in ks)
    sq, sqs = worst("accel", "N")
    note = "" if identified else "  # NOT identified: an upper bound (the record is too short)"
    return "\n".join([
        f"# {PROG}: {path.rsplit('/', 1)[-1]}, {series.seconds:.1f} s static at {1 / series.period_s:.1f} Hz; "
        "the largest of the three axes",
        "[attitude]",
        f"sigma_r = {_fmt(sr)}  # rad/s/sqrt(Hz), gyro angle random walk (x, y, z: {', '.join(map(_fmt, srs))})",
        f"sigma_w = {_fmt(sw)}  # rad/s/sqrt(s), gyro rate random walk{note}",
        "[translation]",
        f"sigma_q = {_fmt(sq)}  # m/s/sqrt(s), accelerometer velocity random walk (x, y, z: {', '.join(map(_fmt, sqs))})",
    ])


def plot(res, png, title):
    import matplotlib  # noqa: PLC0415
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, prefix, unit in ((axs[0], "gyro", "rad/s"), (axs[1], "accel", "m/s$^2$")):
        for name in AXES:
            if not name.startswith(prefix):
                continue
            r = res[name]
            line, = ax.loglog(r["taus"], r["adev"], ".", label=name)
            f = r["fit"]
            t = r["taus"]
            model = np.sqrt(allan_fit.design(t, f["with_b"]) @ f["x"])
            ax.loglog(t, model, "-", color=line.get_color(), lw=0.8)
        ax.set_xlabel("tau (s)")
        ax.set_ylabel(f"Allan deviation ({unit})")
        ax.grid(True, which="both", lw=0.3)
        ax.legend()
    fig.suptitle(title + " (dots: overlapping Allan deviation; lines: fitted N, B, K model)")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("csv", help="sensor CSV version 2 with imu or imu_rate rows, recorded at rest")
    ap.add_argument("--plot", metavar="PNG", help="write the log-log plot")
    ap.add_argument("--toml", action="store_true", help="print the settings snippet")
    ap.add_argument("--start", type=float, help="use rows from this many seconds after the first")
    ap.add_argument("--end", type=float, help="use rows up to this many seconds after the first")
    ap.add_argument("--rest", action="store_true", help="use the longest stretch at rest (1-s windows)")
    ap.add_argument("--no-bias-instability", action="store_true", help="fit N and K only")
    ap.add_argument("--tau-min", type=float, default=TAU_MIN_S,
                    help=f"shortest tau fitted, s (default {TAU_MIN_S}: above the IMU's own filtering)")
    args = ap.parse_args(argv)
    try:
        series = select(args.csv, args.start, args.end, args.rest)
    except FormatError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    if not args.tau_min >= 0:
        print(f"{PROG}: --tau-min must be >= 0", file=sys.stderr)
        return 1
    res = analyse(series, not args.no_bias_instability, args.tau_min)
    print(report(series, res, args.csv))
    if args.plot:
        try:
            plot(res, args.plot, args.csv.rsplit("/", 1)[-1])
        except OSError as e:
            print(f"{PROG}: cannot write {args.plot}: {e.strerror}", file=sys.stderr)
            return 1
    if args.toml:
        print(toml_snippet(series, res, args.csv))
    return 0


if __name__ == "__main__":
    sys.exit(main())
