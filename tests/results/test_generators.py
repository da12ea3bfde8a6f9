#!/usr/bin/python3
"""The report generators refuse a work tree with uncommitted changes (tools/results/provenance.py),
and refuse a non-finite statistic (null in heliest-results' JSON) instead of passing it as a goal met;
make_manoeuvres.py's goal checks fail on a missed goal.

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
        for rel in ("tools/make-report", "tools/make-performance", "tools/make-manoeuvres",
                    "tools/results/provenance.py"):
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

    def test_make_manoeuvres_refuses(self):
        r = self.generator("make-manoeuvres", "--no-build")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("uncommitted changes", r.stderr)

    def test_make_manoeuvres_allow_dirty_goes_on(self):
        r = self.generator("make-manoeuvres", "--no-build", "--allow-dirty")
        self.assertNotEqual(r.returncode, 3, r.stderr)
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


class ManoeuvreGoals(unittest.TestCase):
    """make_manoeuvres.py check on results made here: every case at a value known to meet the goals
    passes; one coupled NEES outside its 99.9 % bounds, a coupled attitude RMS above 0.1 deg, a
    coupled mode less accurate than the decoupled one in the paper's scenario, or a missing case fail."""

    def setUp(self):
        sys.path.insert(0, str(ROOT / "tools" / "results"))
        import make_manoeuvres
        self.mm = make_manoeuvres
        self.dir = Path(tempfile.mkdtemp(prefix="heliest-manoeuvres-"))

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write(self, rms=0.05, nees_scale=1.0, paper_ratio=0.9, drop=None):
        import json
        for case, scenario, tilt, mode in self.mm.CASES:
            if case == drop:
                continue
            att = rms * (paper_ratio if mode == "coupled + tilt aid" else 1.0)
            m = {}
            for q, axes in (("attitude", ("phi", "theta", "psi")), ("position", ("north", "east", "down")),
                            ("velocity", ("vn", "ve", "vd")), ("gyro_bias", ("p", "q", "r"))):
                for a in axes:
                    for group in ("filter", "raw"):
                        for stat in ("rms", "max"):
                            m[f"{group}.{q}.{stat}.{a}"] = {"mean": att, "sd": 0.01, "min": 0, "max": 1}
            cons = {}
            for name in self.mm.NEES[mode]:
                dof = int("".join(c for c in name if c.isdigit()))  # "nees.coupled15": 15
                # Bounds of about the 99.9 % ones for 50 runs
                cons[name] = {"dof": dof, "average": dof * nees_scale, "lower999": 0.7 * dof, "upper999": 1.4 * dof,
                              "inside999": 0.7 * dof <= dof * nees_scale <= 1.4 * dof, "samples": 50}
            doc = {"seeds": list(range(1, 51)), "feedback": [
                {"source": "estimator", "runs": 50, "failed": 0, "failures": [], "metrics": m, "consistency": cons}]}
            (self.dir / f"{case}.json").write_text(json.dumps(doc))

    def check(self):
        return run([sys.executable, str(ROOT / "tools/results/make_manoeuvres.py"), "check", str(self.dir)], self.dir)

    def test_goals_met(self):
        self.write()
        r = self.check()
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertNotIn("MISSED", r.stdout)

    def test_nees_outside_fails(self):
        self.write(nees_scale=2.0)
        r = self.check()
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("MISSED turn, paper tilt sensor: nees.coupled15", r.stdout)

    def test_attitude_above_the_goal_fails(self):
        self.write(rms=0.2)
        r = self.check()
        self.assertEqual(r.returncode, 1)
        self.assertIn("MISSED turn, paper tilt sensor: coupled attitude RMS phi", r.stdout)

    def test_coupled_less_accurate_in_the_papers_scenario_fails(self):
        self.write(paper_ratio=1.2)
        r = self.check()
        self.assertEqual(r.returncode, 1)
        self.assertIn("MISSED paper: coupled (tilt aid) / decoupled", r.stdout)

    def test_missing_case_is_named(self):
        self.write(drop="dash-paper-coupled")
        r = self.check()
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("missing results: dash-paper-coupled", r.stderr)
        self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
