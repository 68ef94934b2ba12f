"""ehctl reproduce ehb: report with paper A's numbers beside ours, CSV traces, and PNG
plots a person can read (checked for size and for non-blank content)."""
import os
import re
import sys

import pytest


SWEEP_SEEDS = 3


@pytest.fixture(scope="module")
def ehb_report(ehctl_bin, tmp_path_factory):
    """One `reproduce ehb --seeds 1-2 --sweep-seeds 3` run (with plots) for every test of
    this file: the run takes minutes, so the tests read the same output folder. Two seeds
    give every mean its standard error; the seed sweep is checked on 3 seeds (the default
    20 is the same code over more seeds; each sweep seed costs two rig identifications:
    6 seeds were 125 s of CPU for the run, 3 are 70 s)."""
    import subprocess
    out = tmp_path_factory.mktemp("reproduce-ehb") / "rep"
    env = dict(os.environ)
    env.setdefault("EHCTL_PYTHON", sys.executable)
    r = subprocess.run([str(ehctl_bin), "reproduce", "ehb", "--out", str(out), "--seeds", "1-2",
                        "--sweep-seeds", str(SWEEP_SEEDS)],
                       capture_output=True, text=True, encoding="utf-8", timeout=900, env=env)
    assert r.returncode == 0, r.stderr
    return out


def test_reproduce_ehb_writes_report_tables_and_plots(ehb_report):
    out = ehb_report
    report = (out / "report.md").read_text(encoding="utf-8")
    # paper A's figures stand beside ours, row by row
    for paper_value in ("0.200", "0.100", "0.05", "0.18", "0.86", "79.1 %"):
        assert paper_value in report
    assert "Robustness" in report
    for scale in ("0.5", "1.0", "1.5", "2.0"):
        assert re.search(rf"^\| {re.escape(scale)} \|", report, re.M), scale
    assert "float" in report
    # the operating modes (issue 11): regenerative blending's figures, the fail-safe table
    assert "deceleration RMSE" in report and "energy recovered at the wheels [kJ]" in report
    assert re.search(r"^\| silent \| 5 \|", report, re.M)
    for name in ("fig16_rect.png", "fig17_step.png", "fig18_pedal.png", "fig18_pedal_nocomp.png",
                 "modes_regen.png", "modes_failsafe.png"):
        png = out / name
        assert png.stat().st_size > 20_000, name  # a blank figure compresses to far less
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for name in ("ehb-rect.csv", "ehb-step.csv", "ehb-pedal.csv", "ehb-regen.csv",
                 "ehb-failsafe.csv", "ehb-boost.csv"):
        assert (out / name).stat().st_size > 0


def test_reproduce_bad_input(ehctl, tmp_path):
    # --no-plots is checked on `reproduce ehs` (test_ehs_identification.py): one code path
    r = ehctl("reproduce", "nope", "--out", "rep")
    assert r.returncode == 2 and "nope" in r.stderr
    r = ehctl("reproduce", "ehb", "--out", "rep", "--set", "plant.inertia=0")
    assert r.returncode == 2 and "plant.inertia" in r.stderr
    r = ehctl("reproduce", "ehb", "--out", "rep", "--sweep-seeds", "1")  # no standard error
    assert r.returncode == 2 and "--sweep-seeds" in r.stderr


def test_reproduce_ehb_seed_sweep_row_matches_separate_sim_runs(ehctl, ehb_report):
    """The float table's seed sweep, recomputed from separate `ehctl sim` runs (double and
    float on each seed): the seed means of ehb-step's settled RMSE and the paired
    difference's mean ± standard error."""
    import json
    import math
    report = (ehb_report / "report.md").read_text(encoding="utf-8")
    n = SWEEP_SEEDS
    heading = f"#### The same over seeds 1–{n}"
    assert heading in report
    sweep = report.split(heading, 1)[1]
    row = re.search(r"^\| ehb-step \| rmse_mpa \| ([^|]*)\| ([^|]*)\| ([^|]*)\| ([^|]*)\| ([^|]*)\|",
                    sweep, re.M)
    assert row, "no ehb-step rmse_mpa row in the seed sweep"
    mean_double, mean_float = float(row.group(3)), float(row.group(4))
    diff, se = re.match(r"\s*([+-][0-9.]+) ± ([0-9.]+) %", row.group(5)).groups()

    def rmse(scalar, seed):
        out = ehctl("sim", "ehb-step", "--scalar", scalar, "--seed", seed, "--json", "-")
        assert out.returncode == 0, out.stderr
        return json.JSONDecoder().raw_decode(out.stdout)[0]["metrics"]["rmse_mpa"]

    d = [rmse("double", s) for s in range(1, n + 1)]
    f = [rmse("float", s) for s in range(1, n + 1)]
    md, mf = sum(d) / n, sum(f) / n
    diffs = [b - a for a, b in zip(d, f)]
    mdiff = sum(diffs) / n
    sdiff = math.sqrt(sum((x - mdiff) ** 2 for x in diffs) / (n - 1) / n)
    assert mean_double == pytest.approx(md, rel=1e-5)
    assert mean_float == pytest.approx(mf, rel=1e-5)
    assert float(diff) == pytest.approx(100 * mdiff / md, abs=0.006)
    assert float(se) == pytest.approx(100 * sdiff / md, abs=0.006)
