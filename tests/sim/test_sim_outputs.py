#!/usr/bin/python3
"""heliest-sim's outputs: a regular file is written whole or not at all (through a temporary renamed
over it), and anything else (/dev/null, a FIFO, a terminal) is written in place and stays what it
was: renaming a file over /dev/null once replaced the device with a regular file.

Oracle: the file type (stat) of the output path before and after, and the CSV header the reader got.
usage: test_sim_outputs.py HELIEST_SIM
"""
import os
import stat
import subprocess
import sys
import tempfile
import threading
import unittest
from pathlib import Path

SIM = sys.argv.pop(1) if len(sys.argv) > 1 else "heliest-sim"


class Outputs(unittest.TestCase):
    def setUp(self):
        self.dir = Path(tempfile.mkdtemp(prefix="heliest-sim-out-"))

    def tearDown(self):
        for p in self.dir.iterdir():
            p.unlink()
        self.dir.rmdir()

    def test_fifo_stays_a_fifo(self):
        fifo = self.dir / "series.fifo"
        os.mkfifo(fifo)
        got = []
        # A daemon: when the FIFO is replaced, nothing ever opens it for writing and the reader stays
        # blocked; the test then fails instead of hanging.
        reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
        reader.start()
        r = subprocess.run([SIM, "--duration", "0.1", "--out", str(fifo)], capture_output=True, text=True, timeout=60)
        reader.join(timeout=10)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(stat.S_ISFIFO(os.stat(fifo).st_mode), "the FIFO was replaced")
        self.assertTrue(got and got[0].startswith(b"t[s],"), got[:1])
        self.assertEqual(sorted(p.name for p in self.dir.iterdir()), ["series.fifo"])  # no temporary left

    def test_regular_file_is_replaced_whole(self):
        out = self.dir / "series.csv"
        out.write_text("old\n")
        r = subprocess.run([SIM, "--duration", "0.1", "--out", str(out)], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(out.read_text().startswith("t[s],"))
        self.assertEqual(sorted(p.name for p in self.dir.iterdir()), ["series.csv"])

    def test_failed_run_leaves_the_old_file(self):
        out = self.dir / "series.csv"
        out.write_text("old\n")
        r = subprocess.run([SIM, "--duration", "0.1", "--dt", "0.5", "--out", str(out)], capture_output=True, text=True,
                           timeout=60)
        self.assertNotEqual(r.returncode, 0)
        self.assertEqual(out.read_text(), "old\n")


if __name__ == "__main__":
    unittest.main(verbosity=2)
