"""ehctl params ehb and ehctl sim ehb-*: the interface of docs/interfaces.md and paper A's
figures as acceptance checks (issue 3). Each scenario runs in well under a second."""
import json
import re

import pytest
import yaml

SCENARIOS = ("ehb-rect", "ehb-step", "ehb-pedal")
METRIC_KEYS = {"rmse_mpa", "rmse_total_mpa", "max_abs_error_mpa", "time_to_target_s",
               "rise_time_10_90_s", "overshoot_mpa", "steady_state_error_mpa",
               "rmse_measured_mpa", "rmse_total_measured_mpa", "rmse_settled_mpa",
               "rmse_settled_measured_mpa"}


def sim(ehctl, *args):
    r = ehctl("sim", *args, "--json", "out.json")
    assert r.returncode == 0, r.stderr
    return r


def summary(tmp_path):
    return json.loads((tmp_path / "out.json").read_text(encoding="utf-8"))


def test_params_ehb_has_a_unit_on_every_leaf_and_round_trips(ehctl, tmp_path):
    text = ehctl("params", "ehb").stdout
    doc = yaml.safe_load(text)
    assert set(doc) == {"plant", "sensors", "controller", "scenario", "identification"}
    leaves = [line for line in text.splitlines()
              if not line.lstrip().startswith("#") and re.match(r"^\s*\w+:\s*[^\s#]", line)]
    assert len(leaves) > 40
    for line in leaves:
        assert re.search(r"#.*\[[^\]]+\]", line), f"no [unit] in: {line}"
    (tmp_path / "p.yaml").write_text(text, encoding="utf-8")
    again = ehctl("params", "ehb", "--params", "p.yaml")
    assert again.returncode == 0 and again.stdout == text


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_json_summary_has_the_design_keys(ehctl, tmp_path, scenario):
    r = sim(ehctl, scenario, "--seed", "7")
    s = summary(tmp_path)
    assert s["scenario"] == scenario and s["seed"] == 7 and s["scalar"] == "double"
    assert s["controller"] == "smc" and s["friction_comp"] == "on"
    assert set(s["metrics"]) == METRIC_KEYS
    assert f"scenario {scenario}" in r.stdout


def test_runs_are_deterministic_per_seed(ehctl, tmp_path):
    sim(ehctl, "ehb-pedal", "--seed", "3")
    first = summary(tmp_path)
    sim(ehctl, "ehb-pedal", "--seed", "3")
    assert summary(tmp_path) == first
    sim(ehctl, "ehb-pedal", "--seed", "4")
    assert summary(tmp_path)["metrics"] != first["metrics"]  # the noise is really seeded


def test_pedal_angle_sensor_on_another_arm_with_the_same_stroke_lsb_changes_nothing(
        ehctl, tmp_path):
    # 0.5 rad / 4096 on a 0.3 m arm is 150 mm / 4096 of pad stroke, as the default
    # 0.6 rad on 0.25 m: the same codes, and the same desired pressure only if the ECU
    # turns the angle back into stroke with the file's arm radius too (with 0.25 m it
    # would read the stroke 17 % short: 29 % less pressure at the 8.4 MPa peak).
    def run(*extra):
        sim(ehctl, "ehb-pedal", "--csv", "trace.csv", *extra)
        lines = (tmp_path / "trace.csv").read_text(encoding="utf-8").splitlines()
        column = lines[0].split(",").index("p_des_mpa")
        peak = max(float(line.split(",")[column]) for line in lines[1:])
        return peak, summary(tmp_path)["metrics"]

    peak, default = run()
    other_peak, other = run("--set", "sensors.pedal_arm_radius=0.3",
                            "--set", "sensors.pedal_angle_span=0.5")
    assert peak > 1.0 and other_peak == pytest.approx(peak, rel=1e-6)
    for key in ("rmse_mpa", "max_abs_error_mpa"):
        assert other[key] == pytest.approx(default[key], rel=1e-3), key


def test_pedal_ratio_is_one_linkage_for_plant_and_map(ehctl, tmp_path):
    # The map p = a·d + b·d², d = x_pr − 2.8 mm (pressure_map.hpp defaults, given rather
    # than measured on the plant: controller.identify_map=false). The filtered
    # pedal stroke at the peak is the same in both runs (same sensor, same filter); the
    # desired pressure follows the file's ratio only if the ECU's map takes it too.
    a, b, idle = 1e8, 8e9, 2.8e-3

    def peak(*extra):
        sim(ehctl, "ehb-pedal", "--csv", "trace.csv", "--set", "controller.identify_map=false", *extra)
        lines = (tmp_path / "trace.csv").read_text(encoding="utf-8").splitlines()
        column = lines[0].split(",").index("p_des_mpa")
        return max(float(line.split(",")[column]) for line in lines[1:]) * 1e6

    p_default = peak()
    d = (-a + (a * a + 4 * b * p_default) ** 0.5) / (2 * b)
    pedal = (d + idle) * 3.4
    d4 = pedal / 4 - idle
    assert peak("--set", "plant.pedal_ratio=4") == pytest.approx(a * d4 + b * d4 * d4, rel=1e-5)


def test_csv_trace_is_one_row_per_millisecond(ehctl, tmp_path):
    sim(ehctl, "ehb-rect", "--csv", "trace.csv")
    lines = (tmp_path / "trace.csv").read_text(encoding="utf-8").splitlines()
    header = lines[0].split(",")
    assert header[:4] == ["t_s", "pedal_stroke_m", "p_des_mpa", "p_m_mpa"]
    assert len(lines) - 1 == 1500
    last = dict(zip(header, map(float, lines[-1].split(","))))
    assert last["t_s"] == pytest.approx(1.499)
    assert abs(last["p_m_mpa"]) < 0.05  # released: back to 0


# Paper A's figures. Under the default (honest) conditions these are results, reported
# by `ehctl reproduce ehb` as seed means; what is asserted here is behaviour that does not
# depend on meeting them: the rectangle is fast (motor torque), every 1 MPa step enters
# its band, and with the Tustin truth that four lines can match, compensation cuts the
# pedal error (seeds 1-3: 0.086 -> 0.056 MPa on the measured pressure).
def test_rect_reaches_ten_megapascal_within_200_ms(ehctl, tmp_path):
    sim(ehctl, "ehb-rect")
    m = summary(tmp_path)["metrics"]
    assert m["time_to_target_s"] <= 0.200
    assert m["steady_state_error_mpa"] < 0.1
    assert m["overshoot_mpa"] is not None


def test_one_megapascal_steps_all_reach_their_band(ehctl, tmp_path):
    sim(ehctl, "ehb-step")
    m = summary(tmp_path)["metrics"]
    assert m["time_to_target_s"] is not None and m["time_to_target_s"] < 0.5
    assert m["rmse_settled_measured_mpa"] <= 0.05


def test_compensation_helps_where_the_four_lines_match_the_truth(ehctl, tmp_path):
    tustin = ("--set", "plant.friction.model=tustin")
    sim(ehctl, "ehb-pedal", "--friction-comp", "on", *tustin)
    with_comp = summary(tmp_path)["metrics"]["rmse_measured_mpa"]
    sim(ehctl, "ehb-pedal", "--friction-comp", "off", *tustin)
    without = summary(tmp_path)["metrics"]["rmse_measured_mpa"]
    assert with_comp < 0.85 * without
    sim(ehctl, "ehb-step", "--friction-comp", "off", *tustin)
    assert summary(tmp_path)["metrics"]["time_to_target_s"] is None  # sticks short of a band


def test_pid_baseline_runs(ehctl, tmp_path):
    sim(ehctl, "ehb-step", "--controller", "pid")
    assert summary(tmp_path)["controller"] == "pid"


# Paper B's two-module fuzzy controller on the EHB (issue 4). No paper has it: the
# thresholds are what it achieves (seed 1: rect 0.335 s / 0.009 MPa, steps 0.037 s
# with and 0.102 s without compensation, pedal 0.024 / 0.026 MPa), with margin.
@pytest.mark.parametrize("comp", ["on", "off"])
@pytest.mark.parametrize("scalar", ["double", "float"])
def test_fuzzy_reaches_the_targets_and_tracks_the_pedal(ehctl, tmp_path, comp, scalar):
    common = ("--controller", "fuzzy", "--friction-comp", comp, "--scalar", scalar)
    sim(ehctl, "ehb-rect", *common)
    s = summary(tmp_path)
    assert s["controller"] == "fuzzy" and s["friction_comp"] == comp and s["scalar"] == scalar
    m = s["metrics"]
    assert m["time_to_target_s"] <= 0.40        # slew-limited by E_d (header), no overshoot
    assert m["overshoot_mpa"] < 0.1
    assert m["steady_state_error_mpa"] < 0.03
    sim(ehctl, "ehb-step", *common)
    m = summary(tmp_path)["metrics"]
    assert m["time_to_target_s"] <= 0.15        # every 1 MPa step reaches its 2 % band
    assert m["rmse_mpa"] <= 0.03
    assert m["steady_state_error_mpa"] < 0.03
    sim(ehctl, "ehb-pedal", *common)
    m = summary(tmp_path)["metrics"]
    assert m["rmse_mpa"] <= 0.05
    assert m["max_abs_error_mpa"] <= 0.4


def test_fuzzy_float_matches_double(ehctl, tmp_path):
    got = {}
    for scalar in ("double", "float"):
        sim(ehctl, "ehb-pedal", "--controller", "fuzzy", "--scalar", scalar)
        got[scalar] = summary(tmp_path)["metrics"]["rmse_mpa"]
    assert got["float"] == pytest.approx(got["double"], rel=0.03)


def test_friction_scale_changes_the_plant_not_the_compensator(ehctl, tmp_path):
    # More true friction, more error (uncompensated); the compensator is the rig's
    # identification of the nominal plant whatever the scale.
    rmse, compensator = [], []
    for scale in ("0", "1", "2"):
        sim(ehctl, "ehb-pedal", "--friction-comp", "off", "--set", f"plant.friction.scale={scale}")
        s = summary(tmp_path)
        rmse.append(s["metrics"]["rmse_mpa"])
        compensator.append({k: v for k, v in s["compensator"].items() if k != "source"})
    assert rmse[0] < rmse[1] < rmse[2]
    assert compensator[0] == compensator[1] == compensator[2]


@pytest.mark.parametrize("args, needle", [
    (("ehb-nope",), "unknown scenario 'ehb-nope'"),
    (("ehb-rect", "--friction-comp", "steady"), "--friction-comp steady"),
    (("ehb-rect", "--controller", "mpc"), "--controller mpc"),
    (("ehb-rect", "--controller", "fuzzy", "--set", "controller.fuzzy.error_scale=0"),
     "controller.fuzzy.error_scale"),
    (("ehb-rect", "--scalar", "half"), "half"),
    (("ehb-rect", "--set", "plant.inertia=-1"), "plant.inertia"),
    (("ehb-rect", "--set", "plant.friction.scale=-1"), "plant.friction.scale"),
    (("ehb-rect", "--set", "plant.friction.positive.f_s=0.01"), "plant.friction.positive.f_s"),
    (("ehb-rect", "--set", "sensors.pressure_bits=12.5"), "sensors.pressure_bits"),
    (("ehb-pedal", "--set", "sensors.pedal_arm_radius=0"), "sensors.pedal_arm_radius"),
    (("ehb-pedal", "--set", "sensors.pedal_angle_span=-0.6"), "sensors.pedal_angle_span"),
    # The stroke-range key of the old pedal stroke sensor is gone (now angle span x arm).
    (("ehb-pedal", "--set", "sensors.pedal_span=0.15"), "unknown key 'sensors.pedal_span'"),
    (("ehb-rect", "--set", "controller.nope=1"), "controller.nope"),
])
def test_bad_input_exits_2_naming_the_problem(ehctl, args, needle):
    r = ehctl("sim", *args)
    assert r.returncode == 2, r.stderr
    assert needle in r.stderr
