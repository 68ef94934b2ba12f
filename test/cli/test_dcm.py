"""ehctl params dcm / sim dcm-step: the DC-motor servo's interface (parameter file with a
unit and source on every line, JSON keys, CSV columns, exit 2 on bad input), and what
the physics of the simulated servo guarantees: every quarter-turn step is reached, the
run is deterministic per seed, float agrees with double, and no friction means no
steady-state error beyond the encoder's resolution."""
import json
import math

import pytest
import yaml

from conftest import read_csv

METRICS = {"rmse_rad", "rmse_total_rad", "max_abs_error_rad", "time_to_target_s",
           "rise_time_10_90_s", "overshoot_rad", "steady_state_error_rad"}


def sim(ehctl, tmp_path, *args):
    out = tmp_path / "s.json"
    r = ehctl("sim", "dcm-step", *args, "--json", str(out))
    assert r.returncode == 0, r.stderr
    return json.loads(out.read_text())


def test_params_dcm_is_a_valid_parameter_file_with_sources(ehctl, tmp_path):
    r = ehctl("params", "dcm")
    assert r.returncode == 0, r.stderr
    doc = yaml.safe_load(r.stdout)
    assert doc["plant"]["torque_constant"] == 0.0235 and doc["plant"]["resistance"] == 2.3
    assert doc["plant"]["friction"]["positive"]["f_s"] == 0.006
    assert doc["sensors"]["encoder_counts_per_rev"] == 2000
    # The gains come from the pole placement, not typed in: kp = k(2 w tau - 1).
    tau = (1.08e-6 + 3.4e-6) * 2.3 / 0.0235 ** 2
    w = 2 * math.pi * 30
    assert doc["controller"]["velocity"]["kp"] == pytest.approx(0.0235 * (2 * w * tau - 1), rel=1e-12)
    assert "resistance" not in doc["controller"]  # derived from plant.*, not a key
    for line in r.stdout.splitlines():
        key_value = line.split("#")[0].rstrip()
        if key_value and not key_value.endswith(":"):  # a value, not a section
            assert "[" in line.split("#", 1)[1], f"no unit comment: {line}"
    f = tmp_path / "p.yaml"
    f.write_text(r.stdout)
    assert ehctl("params", "dcm", "--params", str(f)).stdout == r.stdout


def test_json_keys_defaults_and_csv_columns(ehctl, tmp_path):
    csv = tmp_path / "t.csv"
    s = sim(ehctl, tmp_path, "--csv", str(csv))
    assert (s["scenario"], s["controller"], s["friction_comp"]) == ("dcm-step", "cascade", "on")
    assert set(s["metrics"]) == METRICS
    m = s["metrics"]
    assert m["time_to_target_s"] < 0.2 and m["overshoot_rad"] < 0.05
    assert m["max_abs_error_rad"] == pytest.approx(math.pi / 2, rel=0.01)  # at each step
    header, data = read_csv(csv)
    assert header == ["t_s", "position_reference_rad", "position_rad", "position_measured_rad",
                      "error_rad", "velocity_rad_s", "velocity_estimate_rad_s",
                      "velocity_reference_rad_s", "current_a", "current_measured_a", "voltage_v",
                      "friction_torque_nm", "friction_compensation_nm", "fault"]
    assert len(data) == 2501 and data[-1, 0] == pytest.approx(2.5)
    assert abs(data[:, header.index("voltage_v")]).max() <= 24.0
    # The encoder reads whole counts of 2*pi/2000 rad.
    counts = data[:, header.index("position_measured_rad")] / (2 * math.pi / 2000)
    assert abs(counts - counts.round()).max() < 1e-6


def test_seed_scalar_and_compensation(ehctl, tmp_path):
    a, b = sim(ehctl, tmp_path, "--seed", "3"), sim(ehctl, tmp_path, "--seed", "3")
    assert a["metrics"] == b["metrics"]
    f = sim(ehctl, tmp_path, "--seed", "3", "--scalar", "float")
    assert f["metrics"]["time_to_target_s"] == pytest.approx(a["metrics"]["time_to_target_s"], rel=0.05)
    off = sim(ehctl, tmp_path, "--friction-comp", "off")
    assert off["friction_comp"] == "off" and off["metrics"] != sim(ehctl, tmp_path)["metrics"]


def test_without_friction_the_steady_error_is_below_one_encoder_count(ehctl, tmp_path):
    s = sim(ehctl, tmp_path, "--set", "plant.friction.scale=0", "--friction-comp", "off")
    assert s["metrics"]["steady_state_error_rad"] < 2 * math.pi / 2000


@pytest.mark.parametrize("args, says", [
    (("--controller", "pid"), "--controller pid"),
    (("--friction-comp", "steady"), "--friction-comp steady"),
    (("--set", "plant.resistance=0"), "plant.resistance"),
    (("--set", "sensors.current_bits=30"), "sensors.current_bits"),
    (("--set", "plant.substeps=100000"), "plant.substeps"),
    (("--set", "controller.resistance=3"), "controller.resistance"),  # derived, not a key
    (("--compensator", "c.yaml"), "--compensator"),
])
def test_bad_input_exits_2_naming_it(ehctl, args, says):
    r = ehctl("sim", "dcm-step", *args)
    assert r.returncode == 2 and says in r.stderr, r.stderr
