"""The EHB mode scenarios of `ehctl sim` (issue 11): ehb-failsafe for each way the
controller can fail (the acceptance figures: backup within 5 ticks, pressure on the
backup relation within 5 % while the driver brakes, below 0.05 MPa 300 ms after the
release), ehb-regen (the car's kinetic energy accounted for by the machine and the
brakes), ehb-boost (the booster ratio is the pressure gain), and their bad inputs."""
import json

import pytest

FAILSAFE_KEYS = {"ticks_to_backup", "backup_pressure_error_pct", "residual_pressure_mpa"}


def run(ehctl, tmp_path, scenario, *args):
    r = ehctl("sim", scenario, *args, "--json", "out.json")
    assert r.returncode == 0, r.stderr
    return json.loads((tmp_path / "out.json").read_text(encoding="utf-8"))["metrics"]


@pytest.mark.parametrize("fault", ["silent", "fault_flag", "non_finite"])
def test_failsafe_meets_the_acceptance_for_each_fault(ehctl, tmp_path, fault):
    m = run(ehctl, tmp_path, "ehb-failsafe", "--set", f"scenario.fault={fault}")
    assert FAILSAFE_KEYS <= set(m)
    assert m["ticks_to_backup"] == 5
    assert m["backup_pressure_error_pct"] < 5.0
    assert m["residual_pressure_mpa"] < 0.05


def test_failsafe_without_a_fault_never_backs_up(ehctl, tmp_path):
    m = run(ehctl, tmp_path, "ehb-failsafe", "--set", "scenario.fault=none")
    assert m["ticks_to_backup"] is None and m["backup_pressure_error_pct"] is None
    assert m["residual_pressure_mpa"] < 0.05  # the controller releases the brake itself


def test_failsafe_trace_shows_the_switch_at_the_fault(ehctl, tmp_path):
    r = ehctl("sim", "ehb-failsafe", "--csv", "t.csv")
    assert r.returncode == 0, r.stderr
    import numpy as np
    rows = np.genfromtxt(tmp_path / "t.csv", delimiter=",", names=True)
    bad = rows["t_s"][rows["fault"] > 0]
    assert abs(bad[0] - 1.0) < 1e-9  # the scripted fault at scenario.fault_time
    r = ehctl("sim", "ehb-failsafe", "--set", "scenario.fault_time=1.2", "--json", "o.json")
    assert r.returncode == 0, r.stderr


def test_regen_energy_is_the_cars_kinetic_energy(ehctl, tmp_path):
    m = run(ehctl, tmp_path, "ehb-regen")
    kinetic = 0.5 * 1500 * 20.0 ** 2  # the car stops within the run
    assert m["regen_energy_j"] + m["friction_energy_j"] == pytest.approx(kinetic, rel=1e-6)
    assert 0.3 * kinetic < m["regen_energy_j"] < 0.9 * kinetic
    assert m["decel_rmse_mps2"] < 0.2
    assert m["pedal_feel_error_n"] is not None and m["pedal_feel_error_n"] < 10
    # without regeneration the brakes take it all
    m0 = run(ehctl, tmp_path, "ehb-regen", "--set", "scenario.regen.peak_wheel_torque=0")
    assert m0["regen_energy_j"] == 0
    assert m0["friction_energy_j"] == pytest.approx(kinetic, rel=1e-6)


def test_boost_ratio_sets_the_pressure_gain(ehctl, tmp_path):
    for ratio in (3, 5):
        m = run(ehctl, tmp_path, "ehb-boost", "--set", f"scenario.boost_ratio={ratio}")
        assert m["boost_ratio_error_pct"] < 5.0, ratio


@pytest.mark.parametrize("setting", ["scenario.fault=sometimes", "scenario.boost_ratio=0.5",
                                     "scenario.vehicle.mass=0", "scenario.regen.off_speed=9"])
def test_bad_mode_parameters_exit_2_naming_the_key(ehctl, setting):
    r = ehctl("sim", "ehb-regen", "--set", setting)
    assert r.returncode == 2, r.stderr
    assert setting.split("=")[0].split(".")[-1] in r.stderr
