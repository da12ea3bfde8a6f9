#!/usr/bin/python3
"""The commit a generated document (docs/results.md, docs/performance.md) is made from.

usage: provenance.py ROOT [--allow-dirty]
Prints the short hash of ROOT's HEAD. A document generated from a work tree with uncommitted
changes (a tracked file changed, staged or not, or a file git does not ignore left untracked)
describes no commit anyone can check out, so then it prints what is changed on stderr and exits 3,
unless --allow-dirty is given: then it prints "HASH (with uncommitted changes)", which the
generators write into the document. Outside a git checkout it prints "unknown" (a source tarball
has no commit to name). tools/make-report and tools/make-performance call it before any long run.
"""
import subprocess
import sys

DIRTY_EXIT = 3


def git(root, *args):
    return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True)


def commit_of(root, allow_dirty=False):
    """(text to print, exit code) for the tree at root."""
    head = git(root, "rev-parse", "--short", "HEAD")
    if head.returncode != 0:
        return "unknown", 0
    commit = head.stdout.strip()
    status = git(root, "status", "--porcelain", "--untracked-files=normal")
    if status.returncode != 0:
        return f"cannot read the state of the work tree: {status.stderr.strip()}", DIRTY_EXIT
    changed = [line for line in status.stdout.splitlines() if line.strip()]
    if not changed:
        return commit, 0
    if allow_dirty:
        return f"{commit} (with uncommitted changes)", 0
    listing = "\n".join("  " + line for line in changed[:20])
    more = f"\n  ... and {len(changed) - 20} more" if len(changed) > 20 else ""
    return (f"the work tree has uncommitted changes:\n{listing}{more}\n"
            "commit them (or stash them) first, so that the document names a commit that made it; "
            "--allow-dirty generates it anyway, marked as made with uncommitted changes"), DIRTY_EXIT


def main(argv):
    args = [a for a in argv[1:] if a != "--allow-dirty"]
    if len(args) != 1:
        sys.exit(__doc__)
    text, code = commit_of(args[0], allow_dirty=len(args) != len(argv) - 1)
    print(text, file=sys.stderr if code else sys.stdout)
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv))
