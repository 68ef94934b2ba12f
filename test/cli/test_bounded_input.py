"""Bounded work on any input: endless or huge files stop with a clear error (exit 2)
within the stated limits, and the parsers and fits stay O(N log N) (issue 13, item 4).

The large-input cases guard against quadratic algorithms with the subprocess timeout
only: each takes well under a second or two now and minutes to hours at O(N^2)."""
import os
import subprocess
import time

import pytest

from conftest import write_csv

MAX_RSS_MB = 200
WALL_S = 2.0


def run_measured(ehctl_bin, tmp_path, *args, timeout=60):
    """(returncode, stderr, wall seconds) of one ehctl run."""
    start = time.monotonic()
    p = subprocess.Popen([str(ehctl_bin), *map(str, args)], cwd=tmp_path,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         stdin=subprocess.DEVNULL)
    try:
        _, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        pytest.fail(f"ehctl {' '.join(map(str, args))} did not stop within {timeout} s")
    wall = time.monotonic() - start
    return p.returncode, err.decode(errors="replace"), wall


def peak_rss_mb(ehctl_bin, tmp_path, *args):
    """(peak RSS in MB, returncode) of one ehctl run, from its own wait4 rusage."""
    p = subprocess.Popen([str(ehctl_bin), *map(str, args)], cwd=tmp_path,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         stdin=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    return usage.ru_maxrss / 1024.0, p.returncode


GOOD_CSV = "t,v\n0,0.01\n0.001,0.02\n0.002,-0.01\n"


def dev_zero_cases(tmp_path, repo):
    (tmp_path / "in.csv").write_text(GOOD_CSV)
    fis = repo / "examples" / "fis" / "two_rule.fis"
    return {
        "friction --velocity": ["friction", "--model", "lugre", "--velocity", "/dev/zero",
                                "--out", "o.csv"],
        "friction --params": ["friction", "--model", "lugre", "--velocity", "in.csv",
                              "--params", "/dev/zero", "--out", "o.csv"],
        "identify --data": ["identify", "four-line", "--data", "/dev/zero"],
        "fuzzy --fis": ["fuzzy", "--fis", "/dev/zero", "--inputs", "in.csv", "--out", "o.csv"],
        "fuzzy --inputs": ["fuzzy", "--fis", fis, "--inputs", "/dev/zero", "--out", "o.csv"],
        "sim --params": ["sim", "ehb-rect", "--params", "/dev/zero"],
    }


@pytest.mark.parametrize("case", ["friction --velocity", "friction --params", "identify --data",
                                  "fuzzy --fis", "fuzzy --inputs", "sim --params"])
def test_dev_zero_as_any_input_stops_at_once(ehctl_bin, tmp_path, case):
    from conftest import REPO
    args = dev_zero_cases(tmp_path, REPO)[case]
    rc, err, wall = run_measured(ehctl_bin, tmp_path, *args, timeout=30)
    assert rc == 2, (rc, err)
    assert "/dev/zero" in err and "NUL byte" in err, err
    assert wall < WALL_S * 5, wall  # generous for a loaded or sanitizer build; typically ms
    rss, rc = peak_rss_mb(ehctl_bin, tmp_path, *args)
    assert rc == 2
    assert rss < MAX_RSS_MB, rss


def test_endless_line_is_cut_at_the_line_limit(ehctl, tmp_path):
    (tmp_path / "in.csv").write_bytes(b"t,v\n" + b"1" * (2 << 20))
    r = ehctl("friction", "--model", "lugre", "--velocity", "in.csv", "--out", "o.csv")
    assert r.returncode == 2, r.stderr
    assert "in.csv:2: line longer than 1 MiB" in r.stderr


def test_directory_as_params_is_refused(ehctl, tmp_path):
    (tmp_path / "in.csv").write_text(GOOD_CSV)
    (tmp_path / "d").mkdir()
    r = ehctl("friction", "--model", "lugre", "--velocity", "in.csv", "--params", "d",
              "--out", "o.csv")
    assert r.returncode == 2, r.stderr
    assert "d: is a directory" in r.stderr


def test_csv_limits_are_in_the_help(ehctl):
    r = ehctl("--help")
    assert r.returncode == 0
    assert "4000000 data rows" in r.stdout and "NUL byte" in r.stdout


def test_wide_header_duplicate_found_fast(ehctl, tmp_path):
    # 140,000 distinct names (under the 1 MiB line limit) then a repeat of the first:
    # O(cols^2) compares 1e10 pairs.
    names = [f"c{i}" for i in range(140_000)] + ["c0"]
    header = ",".join(names)
    (tmp_path / "in.csv").write_text(header + "\n" + ",".join("1" for _ in names) + "\n")
    r = ehctl("identify", "four-line", "--data", "in.csv")
    assert r.returncode == 2, r.stderr
    column = len(header) - len("c0") + 1
    assert f"in.csv:1:{column}: duplicate column 'c0'" in r.stderr, r.stderr[:300]


def test_duplicate_column_reports_the_first_repeat(ehctl, tmp_path):
    (tmp_path / "in.csv").write_text("v,F,x,F,v\n1,2,3,4,5\n")
    r = ehctl("identify", "four-line", "--data", "in.csv")
    assert r.returncode == 2
    assert "in.csv:1:7: duplicate column 'F'" in r.stderr, r.stderr


def four_line_rows(n):
    """n samples of the default-like four lines with a little deterministic noise."""
    import numpy as np
    rng = np.random.default_rng(3)
    v = rng.uniform(0.001, 0.2, n) * np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
    s = np.abs(v)
    knot = 0.02
    mag = np.where(s < knot, 60 - 1000 * s, 40 + 100 * (s - knot)) + rng.normal(0, 0.5, n)
    return v, np.sign(v) * mag


def test_four_line_on_300k_rows_is_not_quadratic(ehctl, tmp_path):
    v, f = four_line_rows(300_000)
    with open(tmp_path / "in.csv", "w") as out:
        out.write("v,F\n")
        for a, b in zip(v, f):
            out.write(f"{float(a)!r},{float(b)!r}\n")
    r = ehctl("identify", "four-line", "--data", "in.csv")  # 60 s timeout; O(N^2): ~20 min
    assert r.returncode == 0, r.stderr
    import yaml
    lines = yaml.safe_load(r.stdout)["friction"]["four_line"]
    assert abs(lines["positive"]["v_min"] - 0.02) < 2e-3
    assert abs(lines["negative"]["v_min"] - 0.02) < 2e-3


def test_lugre_dynamic_run_check_is_not_quadratic(ehctl, tmp_path):
    # 100,000 two-row runs, the last one repeating run 0: O(runs^2) is 5e9 compares.
    runs = 100_000
    with open(tmp_path / "in.csv", "w") as out:
        out.write("run,t,v,F\n")
        for r_ in range(runs):
            out.write(f"{r_},0,0.001,10\n{r_},0.001,0.002,20\n")
        out.write("0,0,0.001,10\n0,0.001,0.002,20\n")
    r = ehctl("identify", "lugre-dynamic", "--data", "in.csv")
    assert r.returncode == 2, r.stderr
    assert "rows of a run must be contiguous" in r.stderr, r.stderr
