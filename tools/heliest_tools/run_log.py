"""tools/run-log LOG.ulg OUT_DIR [--preset FILE] [--build BUILD]: one PX4 log from file to
heliest's estimate and a comparison with PX4's own, in one command. Writes OUT_DIR/NAME.csv (the
sensor CSV), NAME.reference.csv, NAME.settings.toml (the preset plus the log's declination),
NAME.estimate.csv (heliest-run's estimate), NAME.png (heliest against PX4) and prints the agreement."""
import argparse
import os
import sys

from heliest_tools.make_real_data import ROOT, fmt, plot
from heliest_tools.real_data import run_log


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("out_dir")
    ap.add_argument("--preset", default=os.path.join(ROOT, "configs", "mems.toml"))
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = ap.parse_args(argv)
    heliest_run = os.path.join(args.build, "tools", "heliest-run", "heliest-run")
    if not os.access(heliest_run, os.X_OK):
        print(f"run-log: no {heliest_run}: build first (the README's commands)", file=sys.stderr)
        return 2
    os.makedirs(args.out_dir, exist_ok=True)
    r = run_log(args.log, args.out_dir, heliest_run, args.preset)
    sys.stderr.write(r.get("import_stderr", "") + r.get("run_stderr", ""))
    if "error" in r:
        print(f"run-log: {r['error']}", file=sys.stderr)
        return 1
    a = r["vs_reference"]
    name = os.path.splitext(os.path.basename(args.log))[0]
    png = os.path.join(args.out_dir, name + ".png")
    if a["attitude_samples"]:
        plot(r, png)
    print(f"{r['log']}: against {r['reference_source']}: attitude RMS {fmt(a['attitude_deg']['rms'])} deg "
          f"(p95 {fmt(a['attitude_deg']['p95'])}, max {fmt(a['attitude_deg']['max'])}), tilt RMS "
          f"{fmt(a['tilt_deg']['rms'])} deg, heading RMS {fmt(a['heading_deg']['rms'])} deg, horizontal RMS "
          f"{fmt(a.get('horizontal_m', {}).get('rms'))} m, vertical RMS {fmt(a.get('vertical_m', {}).get('rms'))} m; "
          f"plot {png}")
    return 0
