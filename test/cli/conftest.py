"""Shared helpers for the ehctl command-line tests.

The binary is $EHCTL_BIN, or <repo>/build/src/ehctl. A missing binary is a test
failure, not a skip: a suite that silently tests nothing is worse than a red one.
"""
import os
import pathlib
import subprocess

import pytest

# The EHB runs identify their compensator on the simulated rig first and cache it
# (sim/ehb_rig_identification.hpp): one cache per test session, shared by its runs.
if not os.environ.get("EHCTL_CACHE_DIR"):
    import atexit as _atexit
    import shutil as _shutil
    import tempfile as _tempfile
    os.environ["EHCTL_CACHE_DIR"] = _tempfile.mkdtemp(prefix="ehctl-cache-")
    _atexit.register(_shutil.rmtree, os.environ["EHCTL_CACHE_DIR"], True)

REPO = pathlib.Path(__file__).resolve().parents[2]

# The files that take minutes, longest first: run first, so that on two xdist workers
# (scripts/run-tests.sh: --dist loadfile --no-loadscope-reorder) the short files fill
# in around them instead of one long file running alone at the end.
LONG_FILES = ("test_reproduce.py", "test_ehs_identification.py", "test_campaign.py",
              "test_ehs_rig_identification.py", "test_ehs.py", "test_honest_ehb.py",
              "test_integration_accuracy.py")


def pytest_collection_modifyitems(items):
    def rank(item):
        name = item.path.name
        return LONG_FILES.index(name) if name in LONG_FILES else len(LONG_FILES)

    items.sort(key=rank)  # stable: each file keeps its own order


def ehctl_path():
    # Absolute: the tests run the binary from their own temporary directories.
    return pathlib.Path(os.environ.get("EHCTL_BIN", REPO / "build" / "src" / "ehctl")).resolve()


@pytest.fixture(scope="session")
def ehctl_bin():
    path = ehctl_path()
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.fail(f"ehctl binary not found at {path} (build it, or set EHCTL_BIN)")
    return path


@pytest.fixture
def ehctl(ehctl_bin, tmp_path):
    """run(*args) -> CompletedProcess with text stdout/stderr; cwd is tmp_path."""

    def run(*args, stdin=None, timeout=60):
        return run_ehctl(ehctl_bin, tmp_path, *args, stdin=stdin, timeout=timeout)

    return run


def run_ehctl(ehctl_bin, cwd, *args, stdin=None, timeout=60):
    """One ehctl run in `cwd` (for fixtures wider than a test, which have no tmp_path)."""
    # a sanitizer build runs several times slower (scripts/run-sanitizers.sh sets it)
    timeout *= float(os.environ.get("EHCTL_TIMEOUT_SCALE", "1"))
    return subprocess.run(
        [str(ehctl_bin), *map(str, args)],
        cwd=cwd,
        input=stdin,
        capture_output=True,
        text=True,
        encoding="utf-8",
        timeout=timeout,
    )


def write_csv(path, header, rows):
    """Write rows (sequences of numbers or strings) under a header, full precision."""
    with open(path, "w", encoding="utf-8") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(x if isinstance(x, str) else repr(float(x)) for x in row) + "\n")


def read_csv(path):
    """(header, numpy array of rows) of a CSV written by ehctl."""
    import numpy as np

    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data
