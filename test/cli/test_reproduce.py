"""ehctl reproduce ehb: report with paper A's numbers beside ours, CSV traces, and PNG
plots a person can read (checked for size and for non-blank content)."""
import os
import re
import sys

import pytest


def test_reproduce_ehb_writes_report_tables_and_plots(ehctl, tmp_path):
    os.environ.setdefault("EHCTL_PYTHON", sys.executable)
    r = ehctl("reproduce", "ehb", "--out", "rep")
    assert r.returncode == 0, r.stderr
    out = tmp_path / "rep"
    report = (out / "report.md").read_text(encoding="utf-8")
    # paper A's figures stand beside ours, row by row
    for paper_value in ("0.200", "0.100", "0.05", "0.18", "0.86", "79.1 %"):
        assert paper_value in report
    assert "Robustness" in report
    for scale in ("0.5", "1.0", "1.5", "2.0"):
        assert re.search(rf"^\| {re.escape(scale)} \|", report, re.M), scale
    assert "float" in report
    for name in ("fig16_rect.png", "fig17_step.png", "fig18_pedal.png", "fig18_pedal_nocomp.png"):
        png = out / name
        assert png.stat().st_size > 20_000, name  # a blank figure compresses to far less
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for name in ("ehb-rect.csv", "ehb-step.csv", "ehb-pedal.csv"):
        assert (out / name).stat().st_size > 0


def test_reproduce_without_plots_and_bad_input(ehctl, tmp_path):
    r = ehctl("reproduce", "ehb", "--out", "rep", "--no-plots")
    assert r.returncode == 0, r.stderr
    assert not (tmp_path / "rep" / "fig16_rect.png").exists()
    r = ehctl("reproduce", "nope", "--out", "rep")
    assert r.returncode == 2 and "nope" in r.stderr
    r = ehctl("reproduce", "ehb", "--out", "rep", "--set", "plant.inertia=0")
    assert r.returncode == 2 and "plant.inertia" in r.stderr
