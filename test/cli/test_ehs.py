"""ehctl params ehs / sim ehs-sine|ehs-square: interface and paper B acceptance figures.

Acceptance (issue 4): compensation cuts the sine's error at the maximum force by
>= 80 % (PID) and >= 90 % (fuzzy, seeds 1-5) against uncompensated PID; fuzzy at or
below PID in RMS in every row; the SMC on the EHS no worse than uncompensated PID.
"""
import json
import subprocess

import pytest
import yaml


def sim(ehctl, tmp_path, *args):
    out = tmp_path / "s.json"
    r = ehctl("sim", *args, "--json", str(out))
    assert r.returncode == 0, r.stderr
    return json.loads(out.read_text())


def test_params_ehs_is_a_valid_parameter_file_with_sources(ehctl, tmp_path):
    r = ehctl("params", "ehs")
    assert r.returncode == 0, r.stderr
    doc = yaml.safe_load(r.stdout)
    assert doc["plant"]["bore"] == 0.04 and doc["plant"]["rod"] == 0.028
    assert doc["plant"]["friction"]["positive"]["f_s"] == 456.037
    assert doc["plant"]["spring"]["stiffness_min"] == 180000
    for line in r.stdout.splitlines():
        if ":" in line and not line.lstrip().startswith("#") and not line.rstrip().endswith(":"):
            assert "#" in line, f"no unit/source comment: {line}"
    f = tmp_path / "p.yaml"
    f.write_text(r.stdout)
    again = ehctl("params", "ehs", "--params", str(f))
    assert again.stdout == r.stdout


def test_bad_parameter_names_the_key(ehctl):
    r = ehctl("sim", "ehs-sine", "--set", "plant.rod=0.05")
    assert r.returncode == 2 and "plant.rod" in r.stderr


def test_json_shape_and_defaults(ehctl, tmp_path):
    s = sim(ehctl, tmp_path, "ehs-sine")
    assert s["scenario"] == "ehs-sine" and s["controller"] == "pid"
    assert s["friction_comp"] == "steady"
    assert set(s["metrics"]) == {"rmse_n", "error_at_max_force_n", "max_abs_error_n"}


def test_friction_comp_choices(ehctl, tmp_path):
    off = sim(ehctl, tmp_path, "ehs-sine", "--friction-comp", "off")
    none = sim(ehctl, tmp_path, "ehs-sine", "--friction-comp", "none")
    assert off["friction_comp"] == "none" and off["metrics"] == none["metrics"]
    r = ehctl("sim", "ehs-sine", "--friction-comp", "on")
    assert r.returncode == 2
    assert "none|steady|dynamic" in r.stderr
    r = ehctl("sim", "ehs-sine", "--controller", "mpc")
    assert r.returncode == 2 and "pid|fuzzy|smc" in r.stderr


def test_csv_trace_and_seed(ehctl, tmp_path):
    csv = tmp_path / "t.csv"
    r = ehctl("sim", "ehs-square", "--csv", str(csv), "--seed", "3")
    assert r.returncode == 0, r.stderr
    lines = csv.read_text().splitlines()
    assert lines[0].startswith("t_s,force_command_n,load_cell_n,error_n,pressure_force_n")
    assert len(lines) == 12001 + 1
    a = sim(ehctl, tmp_path, "ehs-square", "--seed", "3")
    b = sim(ehctl, tmp_path, "ehs-square", "--seed", "4")
    assert a["metrics"] != b["metrics"]


def test_float_controller_close_to_double(ehctl, tmp_path):
    d = sim(ehctl, tmp_path, "ehs-sine", "--controller", "fuzzy")
    f = sim(ehctl, tmp_path, "ehs-sine", "--controller", "fuzzy", "--scalar", "float")
    assert f["metrics"]["rmse_n"] == pytest.approx(d["metrics"]["rmse_n"], rel=0.3)


def test_controller_model_follows_the_plant(ehctl, tmp_path):
    # The pressure-calculated force the controller feeds back is (p1 - p2)*A with ITS
    # area: with --set plant.rod it must be the new rig's pi/4*(D^2 - d^2), not the
    # default 6.41e-4 m^2. (The trace's p1, p2 are the true chamber pressures; the
    # controller saw them through 10 kPa noise, hence the median.)
    import numpy as np
    from conftest import read_csv

    for rod in (0.028, 0.02):
        csv = tmp_path / f"rod{rod}.csv"
        r = ehctl("sim", "ehs-sine", "--set", f"plant.rod={rod}", "--csv", csv, "--json", tmp_path / "j")
        assert r.returncode == 0, r.stderr
        header, d = read_csv(csv)
        col = {h: i for i, h in enumerate(header)}
        load = (d[:, col["p1_mpa"]] - d[:, col["p2_mpa"]]) * 1e6
        busy = np.abs(load) > 1e6
        area = np.median(d[busy, col["pressure_force_n"]] / load[busy])
        assert area == pytest.approx(np.pi / 4 * (0.04**2 - rod**2), rel=0.01), rod


def run_metrics(ehctl_bin, path, scenario, ctl, comp, seed=1):
    subprocess.run([str(ehctl_bin), "sim", scenario, "--controller", ctl,
                    "--friction-comp", comp, "--seed", str(seed), "--json", str(path)],
                   check=True, capture_output=True, timeout=60)
    return json.loads(path.read_text())["metrics"]


@pytest.fixture(scope="module")
def table(ehctl_bin, tmp_path_factory):
    """Table 3 at seed 1: (command, controller, compensation) -> metrics."""
    tmp = tmp_path_factory.mktemp("ehs")
    return {(cmd, ctl, comp): run_metrics(ehctl_bin, tmp / f"{cmd}-{ctl}-{comp}.json",
                                          f"ehs-{cmd}", ctl, comp)
            for cmd in ("sine", "square") for ctl in ("pid", "fuzzy", "smc")
            for comp in ("none", "steady", "dynamic")}


def test_pid_compensation_cuts_error_at_max_force_by_80_percent(table):
    base = table["sine", "pid", "none"]["error_at_max_force_n"]
    best = min(table["sine", "pid", c]["error_at_max_force_n"] for c in ("steady", "dynamic"))
    assert best <= 0.2 * base, (best, base)


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_fuzzy_compensation_cuts_error_at_max_force_by_90_percent(ehctl_bin, tmp_path, seed):
    # Issue 4: >= 90 % against uncompensated PID on the sine, for every seed 1-5 (the
    # error at the peak is a few tens of newtons, so one seed alone proves little).
    def fmax(ctl, comp):
        return run_metrics(ehctl_bin, tmp_path / f"{ctl}-{comp}.json", "ehs-sine", ctl, comp,
                           seed)["error_at_max_force_n"]

    base = fmax("pid", "none")
    best = min(fmax("fuzzy", c) for c in ("steady", "dynamic"))
    assert best <= 0.1 * base, (best, base)


def test_fuzzy_rms_at_or_below_pid_in_every_row(table):
    for cmd in ("sine", "square"):
        for comp in ("steady", "dynamic"):
            fuzzy, pid = table[cmd, "fuzzy", comp]["rmse_n"], table[cmd, "pid", comp]["rmse_n"]
            assert fuzzy <= pid, (cmd, comp, fuzzy, pid)


def test_smc_is_stable_and_no_worse_than_uncompensated_pid(table):
    # The EHB's SMC idea on the EHS (ehs_force_smc.hpp) in every row of Table 3: never
    # worse in RMS than the paper's benchmark without compensation, and never further
    # off than the square's 2700 N step plus stiction F_s = 456 N (Table 2): no
    # overshoot (the old velocity-feedback SMC reached 4475 N).
    for cmd in ("sine", "square"):
        limit = table[cmd, "pid", "none"]["rmse_n"]
        for comp in ("none", "steady", "dynamic"):
            m = table[cmd, "smc", comp]
            assert m["rmse_n"] <= limit, (cmd, comp, m["rmse_n"], limit)
            assert m["max_abs_error_n"] <= (2700 if cmd == "square" else 0) + 456, (cmd, comp, m)


def test_friction_is_what_the_pressure_feedback_misses(table):
    # Without compensation the load cell misses roughly the friction at the peak:
    # between F_c (163 N) and F_s (456 N) of Table 2.
    e = table["sine", "pid", "none"]["error_at_max_force_n"]
    assert 163 * 0.8 < e < 456 * 1.1
