"""The executables' common start: find a Python that has the packages a tool needs (the calling
one, else HELIEST_PYTHON, else the virtual environment tools/setup makes in build/venv), then run
the tool's main()."""
import importlib
import importlib.util
import os
import sys


def _has(modules):
    return all(importlib.util.find_spec(m) is not None for m in modules)


def run(module, needs):
    if not _has(needs):
        root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        candidates = [os.environ.get("HELIEST_PYTHON", ""), os.path.join(root, "build", "venv", "bin", "python"),
                      "/usr/bin/python3"]  # (Debian's, with python3-numpy and python3-scipy)
        for py in candidates:
            if py and os.path.isfile(py) and os.path.realpath(py) != os.path.realpath(sys.executable) \
                    and os.environ.get("HELIEST_TOOLS_REEXEC") != py:
                os.environ["HELIEST_TOOLS_REEXEC"] = py
                os.execv(py, [py, sys.argv[0], *sys.argv[1:]])
        prog = os.path.basename(sys.argv[0])
        missing = [m for m in needs if importlib.util.find_spec(m) is None]
        print(f"{prog}: needs the Python package(s) {', '.join(missing)}: run tools/setup test (it makes "
              f"build/venv) or set HELIEST_PYTHON to a Python that has them (tools/deps/python.txt)",
              file=sys.stderr)
        sys.exit(1)
    sys.exit(importlib.import_module(module).main())


def writing_outputs(prog, fn, argv):
    """fn(argv), with an output file that cannot be written reported (exit status 1), not a traceback."""
    try:
        return fn(argv)
    except OSError as e:
        print(f"{prog}: cannot write {e.filename}: {e.strerror}", file=sys.stderr)
        return 1
