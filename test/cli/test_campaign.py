"""ehctl campaign: spec errors, determinism (local pool = Dask LocalCluster), the worst
runs' command lines, resume after a kill, failed runs kept as rows.

The driver runs with $EHCTL_PYTHON (scripts/run-tests.sh sets the venv's python).
"""
import json
import math
import os
import signal
import subprocess
import sys
import time

import distributed  # scripts/install-deps.sh installs pyarrow and distributed: no skipping
import pyarrow.parquet as pq
import pytest

from conftest import REPO

# A small campaign with every distribution kind: 9 samples x 2 controllers. Each drawn
# plant is identified on the rig before its runs (the compensator); one repetition per
# speed instead of paper A's five makes that 10x cheaper, and the campaign's handling of
# it is the same (IDENTIFY is a constant: every run is given it).
IDENTIFY = "  identification.repetitions: 1\n"
SPEC = """\
name: test-small
seed: 11
scenarios: [ehb-pedal]
controllers: [smc, pid]
friction_comp: [on]
samples: 9
parameters:
  plant.friction.scale: {uniform: [0.5, 1.5]}
  plant.bulk_modulus: {uniform: [0.7, 1.3], relative: true}
  sensors.pressure_noise: {normal: [10000, 2000]}
  plant.friction.shape: {list: [exponential, gaussian]}
""" + IDENTIFY
N_RUNS = 18


def env():
    e = dict(os.environ)
    e.setdefault("EHCTL_PYTHON", sys.executable)
    return e


def campaign(ehctl_bin, spec_path, out, *args, timeout=300):
    return subprocess.run([str(ehctl_bin), "campaign", str(spec_path), "--out", str(out),
                           "--no-plots", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, env=env())


def write(path, text):
    path.write_text(text, encoding="utf-8")
    return path


def table(out):
    return pq.read_table(out / "runs.parquet")


@pytest.fixture(scope="module")
def reference(ehctl_bin, tmp_path_factory):
    """The small campaign on the local pool: (spec path, out dir)."""
    d = tmp_path_factory.mktemp("campaign-ref")
    spec = write(d / "spec.yaml", SPEC)
    proc = campaign(ehctl_bin, spec, d / "out")
    assert proc.returncode == 0, proc.stderr
    return spec, d / "out"


def test_table_has_a_row_per_run_with_draws_inside_their_distributions(reference):
    _, out = reference
    t = table(out).to_pydict()
    assert t["run"] == list(range(N_RUNS))
    assert set(t["status"]) == {"ok"}
    # Run i is sample i // 2 with controller smc, pid alternating; both see the same draw.
    assert t["controller"] == ["smc", "pid"] * (N_RUNS // 2)
    for key in ("plant.friction.scale", "plant.bulk_modulus", "sensors.pressure_noise", "seed"):
        assert t[key][0::2] == t[key][1::2]
    assert all(0.5 <= v <= 1.5 for v in t["plant.friction.scale"])
    assert all(0.7 * 1.2e9 <= v <= 1.3 * 1.2e9 for v in t["plant.bulk_modulus"])
    assert all(abs(v - 1e4) <= 3 * 2e3 for v in t["sensors.pressure_noise"])
    assert set(t["plant.friction.shape"]) <= {"exponential", "gaussian"}
    assert len(set(t["plant.friction.scale"])) == N_RUNS // 2  # fresh draws per sample
    assert all(math.isfinite(v) and v > 0 for v in t["rmse_mpa"])
    csv_lines = (out / "runs.csv").read_text().splitlines()
    assert len(csv_lines) == N_RUNS + 1
    assert csv_lines[0].startswith("run,sample,scenario,controller,friction_comp,seed,")


def test_a_run_depends_only_on_the_seed_and_its_number(reference, ehctl_bin, tmp_path):
    # The same spec with fewer samples is a prefix of the reference table (rows are not
    # drawn from one stream in order), and another seed draws other plants.
    _, ref_out = reference
    fewer = write(tmp_path / "fewer.yaml", SPEC.replace("samples: 9", "samples: 3"))
    proc = campaign(ehctl_bin, fewer, tmp_path / "fewer")
    assert proc.returncode == 0, proc.stderr
    assert table(tmp_path / "fewer").equals(table(ref_out).slice(0, 6))
    other = write(tmp_path / "other.yaml",
                  SPEC.replace("seed: 11", "seed: 12").replace("samples: 9", "samples: 3"))
    assert campaign(ehctl_bin, other, tmp_path / "other").returncode == 0
    a = table(tmp_path / "other").column("plant.friction.scale").to_pylist()
    assert not set(a) & set(table(ref_out).column("plant.friction.scale").to_pylist())


def test_dask_local_cluster_gives_the_identical_table(reference, ehctl_bin, tmp_path):
    spec, ref_out = reference
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        proc = campaign(ehctl_bin, spec, tmp_path / "dask", "--scheduler",
                        cluster.scheduler_address, "--batch", "2")
    assert proc.returncode == 0, proc.stderr
    assert "Dask scheduler" in proc.stderr
    assert table(tmp_path / "dask").equals(table(ref_out))
    assert (tmp_path / "dask" / "runs.csv").read_bytes() == (ref_out / "runs.csv").read_bytes()


def test_worst_run_command_lines_reproduce_their_rows(reference):
    _, out = reference
    summary = json.loads((out / "summary.json").read_text())
    rows = table(out).to_pylist()
    assert set(summary["worst"]) >= {"rmse_mpa", "max_abs_error_mpa"}
    for metric, worst in summary["worst"].items():
        row = rows[worst["run"]]
        ok = [r[metric] for r in rows if r["status"] == "ok" and r[metric] is not None]
        assert row[metric] == max(ok) == worst["value"]
        proc = subprocess.run(worst["argv"], capture_output=True, text=True, timeout=60)
        assert proc.returncode == 0, proc.stderr
        again, _ = json.JSONDecoder().raw_decode(proc.stdout)
        for name, value in again["metrics"].items():
            if value is None:
                assert row[name] is None
            else:
                assert value == row[name], name
        assert worst["command"].split()[:3] == [worst["argv"][0], "sim", "ehb-pedal"]


def test_resume_after_kill_runs_only_the_missing_rows(reference, ehctl_bin, tmp_path):
    spec, ref_out = reference
    # Each invocation appends a line to $CAMPAIGN_TEST_LOG, then runs the real ehctl.
    log_script = tmp_path / "logging-ehctl.sh"
    log_script.write_text(f'#!/bin/sh\necho "$*" >> "$CAMPAIGN_TEST_LOG"\nexec "{ehctl_bin}" "$@"\n')
    log_script.chmod(0o755)
    out = tmp_path / "out"
    e = env()
    e["CAMPAIGN_TEST_LOG"] = str(tmp_path / "first.log")
    argv = [str(ehctl_bin), "campaign", str(spec), "--out", str(out), "--no-plots", "--batch", "1",
            "--workers", "1", "--worker-ehctl", str(log_script)]
    proc = subprocess.Popen(argv, env=e, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    journal = out / "journal.jsonl"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if journal.exists() and journal.read_text().count("\n") - 1 >= N_RUNS // 2:
            break
        time.sleep(0.02)
    assert proc.poll() is None, f"finished before it could be killed: {proc.stderr.read()}"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    proc.stderr.close()
    time.sleep(0.5)  # a run in flight finishes on its own; it is not in the journal
    done = {json.loads(line)["run"] for line in journal.read_text().splitlines()[1:]
            if line.endswith("}")}
    assert N_RUNS // 2 <= len(done) < N_RUNS

    e["CAMPAIGN_TEST_LOG"] = str(tmp_path / "second.log")
    second = subprocess.run(argv, env=e, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stderr
    invocations = (tmp_path / "second.log").read_text().splitlines()
    assert len(invocations) == N_RUNS - len(done)
    rows = [json.loads(line) for line in journal.read_text().splitlines()[1:]]
    assert sorted(r["run"] for r in rows) == list(range(N_RUNS))  # no duplicates, none lost
    assert table(out).equals(table(ref_out))


def test_a_journal_line_cut_by_a_kill_is_dropped_and_run_again(reference, ehctl_bin, tmp_path):
    spec, ref_out = reference
    out = tmp_path / "out"
    out.mkdir()
    lines = (ref_out / "journal.jsonl").read_text().splitlines(keepends=True)
    cut = lines[-1][: len(lines[-1]) // 2]  # the last row, half written
    (out / "journal.jsonl").write_text("".join(lines[:-1]) + cut)
    proc = campaign(ehctl_bin, spec, out)
    assert proc.returncode == 0, proc.stderr
    assert f"{N_RUNS - 1} in the journal, 1 to run" in proc.stderr
    assert table(out).equals(table(ref_out))


def test_failed_runs_are_rows_with_their_status(ehctl_bin, tmp_path):
    # f_c and f_s both drawn: each range is valid against the other's centre, but where
    # the draw gives f_c > f_s ehctl refuses the run (exit 2) -> status invalid.
    spec = write(tmp_path / "spec.yaml", """\
seed: 3
scenarios: [ehb-rect]
controllers: [smc, pid, fuzzy]
samples: 6
timeout_s: 2
parameters:
  plant.friction.positive.f_c: {uniform: [0.05, 0.19]}
  plant.friction.positive.f_s: {uniform: [0.12, 0.3]}
""" + IDENTIFY)
    # pid runs crash (SIGSEGV), fuzzy runs hang past timeout_s; smc runs are real.
    fake = tmp_path / "fake-ehctl.sh"
    fake.write_text('#!/bin/sh\ncase " $* " in\n  *" --controller pid "*) kill -SEGV $$ ;;\n'
                    '  *" --controller fuzzy "*) exec sleep 30 ;;\nesac\n'
                    f'exec "{ehctl_bin}" "$@"\n')
    fake.chmod(0o755)
    proc = campaign(ehctl_bin, spec, tmp_path / "out", "--worker-ehctl", fake)
    assert proc.returncode == 0, proc.stderr
    t = table(tmp_path / "out").to_pylist()
    assert [r["run"] for r in t] == list(range(18))
    for r in t:
        if r["controller"] == "pid":
            assert (r["status"], r["message"]) == ("crashed", "killed by SIGSEGV")
        elif r["controller"] == "fuzzy":
            assert r["status"] == "timeout"
        elif r["plant.friction.positive.f_c"] > r["plant.friction.positive.f_s"]:
            assert r["status"] == "invalid" and r["exit_code"] == 2
            assert "f_s" in r["message"]
            assert r["rmse_mpa"] is None
        else:
            assert r["status"] == "ok" and math.isfinite(r["rmse_mpa"])
    smc = [r for r in t if r["controller"] == "smc"]
    assert {r["status"] for r in smc} == {"ok", "invalid"}  # the seed gives both
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["status"]["crashed"] == 6 and summary["status"]["timeout"] == 6


GOOD_TOP = "seed: 1\nscenarios: [ehb-rect]\ncontrollers: [smc]\n"


@pytest.mark.parametrize("body, line, words", [
    # a key ehctl does not have
    (GOOD_TOP + "samples: 4\nparameters:\n  plant.friction.scale: {uniform: [0.5, 1.5]}\n"
     "  sensors.pressure_drift: {uniform: [-5e4, 5e4]}\n", 7, "sensors.pressure_drift"),
    # a range that reaches values ehctl refuses
    (GOOD_TOP + "samples: 4\nparameters:\n  plant.bulk_modulus: {uniform: [-1e8, 1e9]}\n",
     6, "must be > 0"),
    (GOOD_TOP + "samples: 4\nparameters:\n  plant.bulk_modulus: {normal: [1e9, 4e8]}\n",
     6, "reaches -200000000.0"),
    # a whole-number parameter drawn from a continuous range
    (GOOD_TOP + "samples: 4\nparameters:\n  sensors.pressure_bits: {uniform: [10, 14]}\n",
     6, "sensors.pressure_bits"),
    # zero runs
    (GOOD_TOP + "samples: 0\n", 4, "zero runs"),
    ("seed: 1\nscenarios: []\ncontrollers: [smc]\nsamples: 3\n", 2, "zero runs"),
    (GOOD_TOP + "grid: true\nparameters:\n  plant.friction.scale: {list: []}\n", 6, "zero runs"),
    # names ehctl refuses, unknown spec keys
    ("seed: 1\nscenarios: [ehb-rect]\ncontrollers: [smc, lqr]\nsamples: 2\n", 3, "lqr"),
    ("seed: 1\nscenarios: [ehb-rect, ehb-brake]\nsamples: 2\n", 2, "ehb-brake"),
    (GOOD_TOP + "samples: 2\nsample: 3\n", 5, "unknown key 'sample'"),
])
def test_spec_errors_exit_2_with_file_and_line(ehctl_bin, tmp_path, body, line, words):
    spec = write(tmp_path / "bad.yaml", body)
    proc = campaign(ehctl_bin, spec, tmp_path / "out")
    assert proc.returncode == 2, proc.stderr
    assert f"bad.yaml:{line}:" in proc.stderr
    assert words in proc.stderr
    assert not (tmp_path / "out" / "journal.jsonl").exists()


def test_command_line_errors_exit_2(ehctl_bin, tmp_path):
    spec = write(tmp_path / "spec.yaml", GOOD_TOP + "samples: 1\n")
    missing = campaign(ehctl_bin, tmp_path / "nope.yaml", tmp_path / "out")
    assert missing.returncode == 2 and "nope.yaml" in missing.stderr
    bad = campaign(ehctl_bin, spec, tmp_path / "out", "--scheduler", "localhost")
    assert bad.returncode == 2 and "tcp://HOST:PORT" in bad.stderr


def test_a_grid_runs_every_combination_once(ehctl_bin, tmp_path):
    spec = write(tmp_path / "grid.yaml", """\
seed: 4
scenarios: [ehb-rect]
controllers: [pid]
friction_comp: [on, off]
grid: true
repeats: 2
parameters:
  plant.friction.scale: {linspace: [0.5, 1.5, 3]}
  plant.bulk_modulus: {list: [0.9, 1.1], relative: true}
  controller.lambda: 90
""" + IDENTIFY)
    proc = campaign(ehctl_bin, spec, tmp_path / "out")
    assert proc.returncode == 0, proc.stderr
    t = table(tmp_path / "out").to_pylist()
    assert len(t) == 3 * 2 * 2 * 2  # grid points x repeats x compensations
    combos = {}
    for r in t:
        key = (r["plant.friction.scale"], r["plant.bulk_modulus"], r["friction_comp"])
        combos.setdefault(key, set()).add(r["seed"])
    assert set(combos) == {(f, b, c) for f in (0.5, 1.0, 1.5) for b in (0.9 * 1.2e9, 1.1 * 1.2e9)
                           for c in ("on", "off")}
    assert all(len(seeds) == 2 for seeds in combos.values())  # two noise seeds per point
    assert {r["controller.lambda"] for r in t} == {90.0}
    assert {r["identification.repetitions"] for r in t} == {1}
    assert {r["status"] for r in t} == {"ok"}


def test_the_example_spec_checks_and_has_2001_runs(ehctl_bin, tmp_path):
    spec = REPO / "examples" / "campaigns" / "ehb_tolerances.yaml"
    proc = campaign(ehctl_bin, spec, tmp_path / "out", "--check")
    assert proc.returncode == 0, proc.stderr
    assert "2001 runs = 667 samples x 3 cases" in proc.stdout
    assert not (tmp_path / "out").exists()


def test_a_journal_of_another_spec_is_refused(reference, ehctl_bin, tmp_path):
    spec, ref_out = reference
    other = write(tmp_path / "other.yaml",
                  SPEC.replace("seed: 11", "seed: 12").replace("samples: 9", "samples: 3"))
    proc = campaign(ehctl_bin, other, ref_out)
    assert proc.returncode == 2 and "journal of another campaign" in proc.stderr
