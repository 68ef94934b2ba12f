"""Outputs are written safely (issue 13, item 5): a temporary file in the same folder,
renamed into place, so a failed write leaves no truncated file; two options naming one
file are bad usage; outputs are checked before the run; a directory is never deleted."""
import json
import os
import resource
import signal
import subprocess

import pytest


def run_with_file_size_limit(ehctl_bin, cwd, limit_bytes, *args):
    """ehctl with RLIMIT_FSIZE: writes past `limit_bytes` fail (EFBIG), like a full disk."""
    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
    return subprocess.run([str(ehctl_bin), *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, timeout=120, preexec_fn=limit)


def test_failed_write_leaves_no_truncated_file(ehctl_bin, tmp_path):
    r = run_with_file_size_limit(ehctl_bin, tmp_path, 20_000, "sim", "ehb-rect", "--csv", "t.csv")
    assert r.returncode == 1, r.stderr
    assert "t.csv: write failed" in r.stderr
    assert sorted(os.listdir(tmp_path)) == [], os.listdir(tmp_path)


def test_failed_write_keeps_the_previous_file(ehctl_bin, tmp_path):
    (tmp_path / "t.csv").write_text("old\n")
    r = run_with_file_size_limit(ehctl_bin, tmp_path, 20_000, "sim", "ehb-rect", "--csv", "t.csv")
    assert r.returncode == 1, r.stderr
    assert (tmp_path / "t.csv").read_text() == "old\n"
    assert sorted(os.listdir(tmp_path)) == ["t.csv"]


@pytest.mark.parametrize("json_path, csv_path", [
    ("x", "x"), ("x", "./x"), ("sub/../x", "x"), ("link", "x"), ("-", "-")])
def test_same_file_for_two_outputs_is_bad_usage(ehctl, tmp_path, json_path, csv_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "x").write_text("keep\n")
    os.symlink("x", tmp_path / "link")
    r = ehctl("sim", "ehb-rect", "--json", json_path, "--csv", csv_path)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "name the same" in r.stderr and "--json" in r.stderr and "--csv" in r.stderr
    assert (tmp_path / "x").read_text() == "keep\n"


def test_same_missing_file_through_a_symlinked_folder(ehctl, tmp_path):
    (tmp_path / "real").mkdir()
    os.symlink("real", tmp_path / "alias")
    r = ehctl("sim", "ehb-rect", "--json", "real/out", "--csv", "alias/out")
    assert r.returncode == 2, r.stderr
    assert not (tmp_path / "real" / "out").exists()


def test_outputs_written_and_nothing_else_left(ehctl, tmp_path):
    r = ehctl("sim", "ehb-rect", "--json", "s.json", "--csv", "t.csv")
    assert r.returncode == 0, r.stderr
    assert sorted(os.listdir(tmp_path)) == ["s.json", "t.csv"]
    assert json.loads((tmp_path / "s.json").read_text())["scenario"] == "ehb-rect"


def test_a_device_is_written_in_place(ehctl, tmp_path):
    # A private null device (root may mknod): a wrong build that renamed over it
    # replaces this node, never the machine's /dev/null.
    import stat
    node = tmp_path / "null"
    os.mknod(node, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    r = ehctl("sim", "ehb-rect", "--csv", "null")
    assert r.returncode == 0, r.stderr
    assert stat.S_ISCHR(os.stat(node).st_mode)
    assert sorted(os.listdir(tmp_path)) == ["null"]


def test_unwritable_output_reported_before_the_run(ehctl, tmp_path):
    # ehb-pedal takes seconds; the check comes first, so the error is immediate and
    # nothing of the run (its metrics) is printed.
    r = ehctl("sim", "ehb-pedal", "--json", "no/such/folder/s.json")
    assert r.returncode == 1, r.stderr
    assert "no/such/folder/s.json: cannot open file for writing" in r.stderr
    assert r.stdout == ""


def test_directory_as_output_is_bad_usage(ehctl, tmp_path):
    (tmp_path / "d").mkdir()
    r = ehctl("sim", "ehb-rect", "--json", "d")
    assert r.returncode == 2, r.stderr
    assert "d: is a directory" in r.stderr
    assert (tmp_path / "d").is_dir()


def test_hil_unwritable_summary_reported_before_the_run(ehctl, tmp_path):
    r = ehctl("hil", "--scenario", "ehb-rect", "--summary", "no/such/folder/s.json")
    assert r.returncode == 1, r.stderr
    assert "no/such/folder/s.json: cannot open file for writing" in r.stderr
    assert "ticks" not in r.stdout and "[hil]" not in r.stderr, (r.stdout, r.stderr)


def test_hil_log_naming_an_empty_directory_keeps_it(ehctl, tmp_path):
    (tmp_path / "d").mkdir()
    r = ehctl("hil", "--scenario", "ehb-rect", "--log", "d")
    assert r.returncode == 2, r.stderr
    assert "d: is a directory" in r.stderr
    assert (tmp_path / "d").is_dir()


def test_hil_same_file_for_summary_and_log(ehctl, tmp_path):
    r = ehctl("hil", "--scenario", "ehb-rect", "--summary", "x", "--log", "./x")
    assert r.returncode == 2, r.stderr
    assert "name the same" in r.stderr


@pytest.mark.parametrize("command", [
    ["friction", "--model", "lugre", "--velocity", "in.csv", "--out", "o/x.csv"],
    ["identify", "four-line", "--data", "in.csv", "--out", "o/x.yaml"],
    ["params", "friction", "--out", "o/x.yaml"],
])
def test_every_command_checks_its_output_first(ehctl, tmp_path, command):
    (tmp_path / "in.csv").write_text("t,v\n0,0.01\n")  # too short for identify: the output is checked first
    r = ehctl(*command)
    assert r.returncode == 1, r.stderr
    assert "o/x." in r.stderr and "cannot open file for writing" in r.stderr
