"""ehctl params ehs / sim ehs-sine|ehs-square: interface, and paper B's claims as far as
the physics of the simulated rig guarantees them.

Paper B: compensation cuts the sine's error at the maximum force by 80 % (PID) and
90 % (fuzzy) against uncompensated PID, and fuzzy beats PID in RMS in every row. On
this rig (identified compensator, seal friction, valve land leakage) the PID claim
holds; the fuzzy claims hold only without the land leakage, and the tests assert that
mechanism rather than the paper's figures (docs/tuning-notes.md, "EHS results against
paper B"). The SMC is asserted bounded; its comparison with PID is reported.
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


def run_metrics(ehctl_bin, path, scenario, ctl, comp, seed=1, *extra):
    subprocess.run([str(ehctl_bin), "sim", scenario, "--controller", ctl,
                    "--friction-comp", comp, "--seed", str(seed), *extra, "--json", str(path)],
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


# The valve's land leakage (plant.valve_radial_clearance) takes a standing opening to
# hold a load pressure. The PID's integrator supplies it; paper B's fuzzy is PD-type
# (module 2 maps the modified error and its rate to the command), so it holds that
# opening only with a standing modified error, which eats most of its friction
# compensation at the sine's peak (docs/tuning-notes.md, "EHS results against paper B").
NO_LEAKAGE = ("--set", "plant.valve_radial_clearance=0")


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_fuzzy_compensation_at_max_force_and_the_leakage_mechanism(ehctl_bin, tmp_path, seed):
    # Paper B: compensated fuzzy >= 90 % below uncompensated PID. With the leakage it is
    # not (seeds 1-5: 439-444 N against 319-441 N); what the mechanism guarantees:
    def fmax(ctl, comp, *extra):
        return run_metrics(ehctl_bin, tmp_path / f"{ctl}-{comp}.json", "ehs-sine", ctl, comp,
                           seed, *extra)["error_at_max_force_n"]

    # (1) Module 1 adds the estimate F^ to the modified error; at the peak F^ is at
    # least the Coulomb level F_c = 163 N (Table 2), so compensation lowers the fuzzy's
    # own error by at least that much (seeds 1-5: by 310-319 N).
    none = fmax("fuzzy", "none")
    best = min(fmax("fuzzy", c) for c in ("steady", "dynamic"))
    assert best <= none - 163, (best, none)
    # (2) Without the leakage the PD-type fuzzy needs no standing error to hold the peak,
    # and the compensated fuzzy meets the issue's >= 70 % cut against uncompensated PID
    # on the same rig (seeds 1-5: 72-84 %; paper B's 90 % it does not reach).
    base = fmax("pid", "none", *NO_LEAKAGE)
    best = min(fmax("fuzzy", c, *NO_LEAKAGE) for c in ("steady", "dynamic"))
    assert best <= 0.3 * base, (best, base)


@pytest.fixture(scope="module")
def table_without_leakage(ehctl_bin, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ehs-no-leak")
    return {(cmd, ctl, comp): run_metrics(ehctl_bin, tmp / f"{cmd}-{ctl}-{comp}.json",
                                          f"ehs-{cmd}", ctl, comp, 1, *NO_LEAKAGE)
            for cmd in ("sine", "square") for ctl in ("pid", "fuzzy")
            for comp in ("steady", "dynamic")}


def test_fuzzy_against_pid_in_every_row_follows_the_leakage(table, table_without_leakage):
    # Paper B: fuzzy below PID in RMS in every row of Table 3. It holds on the rig
    # without land leakage (seed 1, steady/dynamic: sine 62/48 N against 125/72 N,
    # square 209/209 N against 282/221 N) and not with it (sine 249/220 N against 76/35 N, ...).
    for cmd in ("sine", "square"):
        for comp in ("steady", "dynamic"):
            fuzzy = table_without_leakage[cmd, "fuzzy", comp]["rmse_n"]
            pid = table_without_leakage[cmd, "pid", comp]["rmse_n"]
            assert fuzzy <= pid, (cmd, comp, fuzzy, pid)
    # The mechanism where it is static, the square's 3000 N plateau: the leakage gives
    # the compensated fuzzy a standing error, at least twice what it leaves without the
    # leakage (seed 1: 378/270 N against 72/32 N), and above the PID's, whose integrator
    # holds the opening (104/108 N).
    for comp in ("steady", "dynamic"):
        fuzzy = table["square", "fuzzy", comp]["error_at_max_force_n"]
        assert fuzzy >= 2 * table_without_leakage["square", "fuzzy", comp]["error_at_max_force_n"]
        assert fuzzy > table["square", "pid", comp]["error_at_max_force_n"], comp


def largest_true_friction(ehctl, force_max):
    """Bound on the plant's true friction [N] while the force stays below force_max:
    F_s of Table 2 times the seal factor 1 + c·|Δp| + ripple (ehs_seal_friction.hpp),
    with |Δp|·A <= force_max + the friction itself."""
    plant = yaml.safe_load(ehctl("params", "ehs").stdout)["plant"]
    fr = plant["friction"]
    area = 3.141592653589793 / 4 * (plant["bore"] ** 2 - plant["rod"] ** 2)
    f_s = max(fr["positive"]["f_s"], fr["negative"]["f_s"])
    c = fr["pressure_coefficient"]
    return f_s * (1 + fr["ripple_amplitude"] + c * force_max / area) / (1 - c * f_s / area)


def test_smc_is_bounded_and_compensation_helps_it(ehctl, table):
    # The EHB's SMC idea on the EHS (ehs_force_smc.hpp) in every row of Table 3: no
    # further off than the square's 2700 N step plus the largest true friction, which
    # the pressure feedback cannot see (553 N at the sine's 3000 N: Table 2's F_s with
    # the pressure-energised seal); no overshoot (the old velocity-feedback SMC reached
    # 4475 N). Seed 1, sine: 505/365/121 N for none/steady/dynamic.
    friction = largest_true_friction(ehctl, 3000)
    for cmd in ("sine", "square"):
        for comp in ("none", "steady", "dynamic"):
            m = table[cmd, "smc", comp]
            assert m["max_abs_error_n"] <= (2700 if cmd == "square" else 0) + friction, (cmd, comp, m)
    # On the sine the estimate cancels most of the friction in the load-cell error; the
    # compensator's model misses the seal's pressure term (<= 17 % at 3000 N), the ripple
    # (2 %) and its identification error, so at least half of the RMS goes (seed 1:
    # 276 -> 108 / 49 N). Against uncompensated PID the SMC is reported, not asserted
    # (seed 1, square without compensation: 265.8 N against 261.7 N).
    none = table["sine", "smc", "none"]["rmse_n"]
    for comp in ("steady", "dynamic"):
        assert table["sine", "smc", comp]["rmse_n"] <= 0.5 * none, comp


def test_friction_is_what_the_pressure_feedback_misses(table):
    # Without compensation the load cell misses roughly the friction at the peak:
    # between F_c (163 N) and F_s (456 N) of Table 2.
    e = table["sine", "pid", "none"]["error_at_max_force_n"]
    assert 163 * 0.8 < e < 456 * 1.1
