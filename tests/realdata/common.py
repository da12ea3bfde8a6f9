"""Shared by the real-data tools' tests: the tools' package on the path, a scratch directory, the
public PX4 logs (HELIEST_REALDATA, else ../shared/realdata beside the source tree) and the skip
convention (exit 77, ctest's SKIP_RETURN_CODE)."""
import os
import sys
import tempfile
import unittest

SOURCE = os.environ.get("HELIEST_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))
TOOLS = os.path.join(SOURCE, "tools")
sys.path.insert(0, TOOLS)
SKIP = 77

LOGS = ("sample", "sample_log_small", "sample_logging_tagged_and_default_params", "sample_px4_events",
        "motor_failure", "battery_brownout")


def realdata_dir():
    d = os.environ.get("HELIEST_REALDATA") or os.path.join(os.path.dirname(SOURCE), "shared", "realdata")
    return d if os.path.isfile(os.path.join(d, "sample_log_small.ulg")) else None


def scratch(name):
    base = os.environ.get("HELIEST_TEST_TMP") or tempfile.gettempdir()
    d = os.path.join(base, name)
    os.makedirs(d, exist_ok=True)
    return d


def main(needs_realdata=False):
    if needs_realdata and realdata_dir() is None:
        print("skipped: the public PX4 logs are absent (set HELIEST_REALDATA or put them in ../shared/realdata)")
        sys.exit(SKIP)
    prog = unittest.main(exit=False, verbosity=2)
    r = prog.result
    sys.exit(0 if r.wasSuccessful() and r.testsRun > 0 else 1)
