"""tools/heliest-magcal CSV [--toml]: hard iron b and soft iron W (symmetric) from the magnetometer
rows of a sensor CSV version 2 recorded while rotating, such that |W (m - b)| = F; the residual
(RMS of |W (m - b)| - F, relative to F) before and after, and the coverage of the sphere.
Exit status: 0 fitted, 1 bad input, 3 refused (too little of the sphere covered)."""
import argparse
import sys

import numpy as np

from .ellipsoid import FitError, calibrate, coverage, residual
from .sensor_csv import FormatError, read_sensor_csv

PROG = "heliest-magcal"
FIELD_MIN, FIELD_MAX = 0.15, 1.0  # gauss


def _vec(x):
    return "[" + ", ".join("%.6g" % v for v in x) + "]"


def main(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("csv", help="sensor CSV version 2 with magnetometer rows")
    ap.add_argument("--toml", action="store_true", help="print the [magnetometer] settings snippet")
    ap.add_argument("--field-gauss", type=float, help="the local field strength F (e.g. from the World Magnetic "
                                                       "Model); default: the fit's mean radius (det W = 1)")
    ap.add_argument("--min-coverage", type=float, default=0.25,
                    help="refuse below this fraction of the sphere (100 equal-area cells; default 0.25)")
    ap.add_argument("--max-residual", type=float, default=0.1,
                    help="refuse when the relative residual after the fit exceeds this (default 0.1)")
    ap.add_argument("--warn-coverage", type=float, default=0.5, help="warn below this fraction (default 0.5)")
    args = ap.parse_args(argv)
    try:
        d = read_sensor_csv(args.csv, ["magnetometer"])["magnetometer"]
    except FormatError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    m = np.stack([d[f"mag_{a}_gauss"] for a in "xyz"], axis=-1)
    if args.field_gauss is not None and not args.field_gauss > 0:
        print(f"{PROG}: --field-gauss must be > 0, got {args.field_gauss}", file=sys.stderr)
        return 1
    norms = np.linalg.norm(m, axis=1)
    if m.shape[0] and not np.any(norms > 0):
        print(f"{PROG}: {args.csv}: every magnetometer reading is zero: no field", file=sys.stderr)
        return 1
    if m.shape[0] < 9:
        print(f"{PROG}: {args.csv}: {m.shape[0]} magnetometer readings: at least 9 needed", file=sys.stderr)
        return 1
    print(f"{PROG}: {args.csv}: {m.shape[0]} readings, |m| {np.min(norms):.4g} .. {np.max(norms):.4g} gauss "
          f"(mean {np.mean(norms):.4g})")
    try:
        b, w, f = calibrate(m, args.field_gauss)
    except FitError as e:
        print(f"{PROG}: refused: {args.csv}: {e}", file=sys.stderr)
        return 3
    # The fit must describe Earth's field: 0.22 to 0.67 gauss at the surface (World Magnetic
    # Model), a margin either side for a disturbed site. A fit to a small cap of the sphere gives
    # a tiny ellipsoid around the readings instead (and then every corrected direction looks covered).
    radius = float(np.linalg.det(w / f) ** (-1.0 / 3.0))
    if not FIELD_MIN < radius < FIELD_MAX:
        print(f"{PROG}: refused: the fitted ellipsoid's mean radius is {radius:.4g} gauss, not an Earth field "
              f"({FIELD_MIN}..{FIELD_MAX} gauss): the readings cover too little of the sphere to determine it",
              file=sys.stderr)
        return 3
    # Coverage of the corrected directions (100 equal-area cells of the sphere).
    cov, spread = coverage((m - b) @ w.T)
    print(f"{PROG}: coverage: {100 * cov:.0f} % of the sphere (100 equal-area cells); smallest eigenvalue of "
          f"mean(u u^T) {spread:.3f} (1/3 for the whole sphere, 0 in a plane)")
    before_f = float(np.mean(norms)) if args.field_gauss is None else args.field_gauss
    before = residual(m, np.zeros(3), np.eye(3), before_f)
    after = residual(m, b, w, f)
    print(f"{PROG}: fitted field strength F = {f:.4g} gauss" + ("" if args.field_gauss else " (the fit's mean radius)")
          + f", hard iron {_vec(b)} gauss")
    print(f"{PROG}: residual RMS(|W (m - b)| - F) / F: before {100 * before:.2f} %, after {100 * after:.2f} %")
    if cov < args.min_coverage or spread < 0.02:
        print(f"{PROG}: refused: the rotations covered too little of the sphere ({100 * cov:.0f} % "
              f"(minimum {100 * args.min_coverage:.0f} %), or nearly in one plane): b and W are not determined; rotate "
              "the vehicle about all three axes", file=sys.stderr)
        return 3
    if after > args.max_residual:
        print(f"{PROG}: refused: after the fit the readings still scatter {100 * after:.1f} % about one field "
              f"strength (maximum {100 * args.max_residual:.0f} %): not one constant field (a disturbed site, "
              "motor or battery currents?); b and W would be meaningless", file=sys.stderr)
        return 3
    if not after < before:
        print(f"{PROG}: refused: the fit does not improve on the raw readings (residual {100 * before:.2f} % -> "
              f"{100 * after:.2f} %)", file=sys.stderr)
        return 3
    if cov < args.warn_coverage:
        print(f"{PROG}: warning: only {100 * cov:.0f} % of the sphere covered: b and W are poorly determined",
              file=sys.stderr)
    if args.toml:
        print(f"# {PROG}: {args.csv.rsplit('/', 1)[-1]}, {m.shape[0]} readings, residual {100 * after:.2f} % "
              f"(before {100 * before:.2f} %), coverage {100 * cov:.0f} %, F = {f:.4g} gauss")
        print("[magnetometer]")
        print(f"hard_iron = {_vec(b)}  # gauss, sensor axes")
        print("soft_iron = [" + ", ".join(_vec(r) for r in w) + "]  # corrected = soft_iron (reading - hard_iron)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
