#!/usr/bin/python3
"""The report generators refuse a work tree with uncommitted changes (tools/results/provenance.py),
and refuse a non-finite statistic (null in heliest-results' JSON) instead of passing it as a goal met.

Oracle: git repositories built here, whose state (clean, a tracked file changed, a staged change,
an untracked file, an ignored file) is known by construction; the generators tools/make-report and
tools/make-performance are run on such a copy and must stop before building anything.
usage: test_provenance.py SOURCE_ROOT
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ROOT = Path(sys.argv.pop(1) if len(sys.argv) > 1 else Path(__file__).parents[2]).resolve()
PROVENANCE = ROOT / "tools" / "results" / "provenance.py"


def run(cmd, cwd, **kw):
    env = dict(os.environ, GIT_AUTHOR_NAME="t", GIT_AUTHOR_EMAIL="t@t", GIT_COMMITTER_NAME="t",
               GIT_COMMITTER_EMAIL="t@t", GIT_CONFIG_GLOBAL="/dev/null", GIT_CONFIG_NOSYSTEM="1")
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env, **kw)


class Repo:
    """A throw-away git repository holding the generators (copied from the source tree)."""

    def __init__(self):
        self.dir = Path(tempfile.mkdtemp(prefix="heliest-provenance-"))
        for rel in ("tools/make-report", "tools/make-performance", "tools/results/provenance.py"):
            dst = self.dir / rel
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / rel, dst)
        (self.dir / ".gitignore").write_text("/out/\n")
        (self.dir / "README").write_text("one\n")
        run(["git", "init", "-q"], self.dir)
        run(["git", "add", "-A"], self.dir)
        run(["git", "commit", "-q", "-m", "initial"], self.dir)
        self.head = run(["git", "rev-parse", "--short", "HEAD"], self.dir).stdout.strip()

    def provenance(self, *args):
        return run([sys.executable, str(self.dir / "tools/results/provenance.py"), str(self.dir), *args], self.dir)

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


class Provenance(unittest.TestCase):
    def setUp(self):
        self.repo = Repo()
        self.assertTrue(self.repo.head)

    def tearDown(self):
        self.repo.close()

    def assertRefused(self, r):
        self.assertEqual(r.returncode, 3, r.stdout + r.stderr)
        self.assertIn("uncommitted changes", r.stderr)
        self.assertEqual(r.stdout, "")

    def test_clean_tree_names_head(self):
        r = self.repo.provenance()
        self.assertEqual((r.returncode, r.stdout.strip()), (0, self.repo.head), r.stderr)

    def test_ignored_files_do_not_count(self):
        (self.repo.dir / "out").mkdir()
        (self.repo.dir / "out" / "monte-carlo.json").write_text("{}")
        r = self.repo.provenance()
        self.assertEqual((r.returncode, r.stdout.strip()), (0, self.repo.head), r.stderr)

    def test_changed_tracked_file_is_refused(self):
        (self.repo.dir / "README").write_text("two\n")
        r = self.repo.provenance()
        self.assertRefused(r)
        self.assertIn("README", r.stderr)

    def test_staged_change_is_refused(self):
        (self.repo.dir / "README").write_text("two\n")
        run(["git", "add", "README"], self.repo.dir)
        self.assertRefused(self.repo.provenance())

    def test_untracked_file_is_refused(self):
        (self.repo.dir / "new.cpp").write_text("int x;\n")
        r = self.repo.provenance()
        self.assertRefused(r)
        self.assertIn("new.cpp", r.stderr)

    def test_allow_dirty_marks_the_commit(self):
        (self.repo.dir / "README").write_text("two\n")
        r = self.repo.provenance("--allow-dirty")
        self.assertEqual((r.returncode, r.stdout.strip()), (0, f"{self.repo.head} (with uncommitted changes)"))

    def test_allow_dirty_on_clean_tree_is_plain(self):
        r = self.repo.provenance("--allow-dirty")
        self.assertEqual((r.returncode, r.stdout.strip()), (0, self.repo.head))

    def test_not_a_checkout_is_unknown(self):
        shutil.rmtree(self.repo.dir / ".git")
        r = self.repo.provenance()
        self.assertEqual((r.returncode, r.stdout.strip()), (0, "unknown"))


class Generators(unittest.TestCase):
    """The shell generators stop (exit 3) before they build or run anything on a dirty tree."""

    def setUp(self):
        self.repo = Repo()
        (self.repo.dir / "README").write_text("dirty\n")
        self.missing = self.repo.dir / "no-build"  # a build directory that does not exist

    def tearDown(self):
        self.repo.close()

    def generator(self, name, *args):
        return run(["bash", str(self.repo.dir / "tools" / name), "--build", str(self.missing), *args], self.repo.dir,
                   timeout=60)

    def test_make_report_refuses(self):
        r = self.generator("make-report", "--no-build")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("uncommitted changes", r.stderr)
        self.assertNotIn("not built", r.stderr)

    def test_make_report_allow_dirty_goes_on(self):
        r = self.generator("make-report", "--no-build", "--allow-dirty")
        self.assertNotEqual(r.returncode, 3, r.stderr)
        self.assertIn("not built", r.stderr)  # got past the check, to the missing binaries

    def test_make_report_quick_writes_no_docs_and_goes_on(self):
        r = self.generator("make-report", "--no-build", "--quick")
        self.assertIn("not built", r.stderr)

    def test_make_performance_refuses(self):
        r = self.generator("make-performance")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("uncommitted changes", r.stderr)

    def test_make_performance_allow_dirty_goes_on(self):
        r = self.generator("make-performance", "--allow-dirty")
        self.assertNotEqual(r.returncode, 3, r.stderr)
        self.assertNotIn("uncommitted changes", r.stderr)


class ReportRefusesNonFinite(unittest.TestCase):
    """make_report.py check: a null (heliest-results' NaN) or NaN statistic fails loudly."""

    def check(self, value):
        d = Path(tempfile.mkdtemp(prefix="heliest-report-"))
        try:
            metric = '{"mean": %s, "sd": 0, "min": 0, "max": 0}' % value
            (d / "monte-carlo.json").write_text(
                '{"settings": {}, "seeds": [1], "feedback": [{"source": "estimator", "runs": 1, "failed": 0, '
                '"failures": [], "metrics": {"filter.attitude.rms.phi": %s}, "consistency": {}}]}' % metric)
            return run([sys.executable, str(ROOT / "tools/results/make_report.py"), "check", str(d)], d)
        finally:
            shutil.rmtree(d, ignore_errors=True)

    def test_null_is_refused(self):
        r = self.check("null")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("not finite", r.stderr)
        self.assertIn("filter.attitude.rms.phi.mean", r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_nan_is_refused(self):
        r = self.check("NaN")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("not finite", r.stderr)

    def test_finite_gets_past_the_refusal(self):
        r = self.check("0.01")
        self.assertNotIn("not finite", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
