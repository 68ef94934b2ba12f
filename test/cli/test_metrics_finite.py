"""A non-finite metric is a failure naming the metric (exit 1), never shown as a missing
figure; a target never reached keeps its own representation (null in JSON, "n/a" in
text, exit 0). HIL durations shorter than one tick are bad usage (issue 13, item 8)."""
import json

import pytest

from conftest import run_ehctl


@pytest.fixture(scope="module")
def given(ehctl_bin, tmp_path_factory):
    """Arguments that give a sim the compensator and the P-S map, so that it runs no
    rig identification: one `identify rig ehb` (on the default plant) for the file.
    Under the sanitizer build an identification takes about a minute of CPU, a run
    of these scenarios about a second."""
    path = tmp_path_factory.mktemp("compensator") / "c.yaml"
    r = run_ehctl(ehctl_bin, path.parent, "identify", "rig", "ehb", "--out", path, timeout=600)
    assert r.returncode == 0, r.stderr
    return ["--compensator", path, "--set", "controller.identify_map=false"]


def test_diverged_run_fails_naming_the_metric(ehctl, tmp_path, given):
    # One RK4 sub-step per 1 ms tick passes validation (>= 1) and blows up on the
    # master chamber's 34 us time constant. The compensator and the P-S map are given,
    # so the rig identifications (which would fail first, on the same plant) are not run.
    r = ehctl("sim", "ehb-rect", "--set", "plant.substeps=1", *given, "--json", "s.json")
    assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
    assert "metric rmse_total_mpa is NaN" in r.stderr, r.stderr
    assert "n/a" not in r.stdout
    assert not (tmp_path / "s.json").exists()


def test_target_never_reached_is_null_and_exit_0(ehctl, tmp_path, given):
    # Friction scaled by 1e300: the motor can never reach the 10 MPa band, the run stays
    # finite. On the Tustin family the plant's stick test holds the rotor; the LuGre
    # family's bristle dynamics cannot be integrated at such a scale.
    r = ehctl("sim", "ehb-rect", "--set", "plant.friction.scale=1e300",
              "--set", "plant.friction.model=tustin", *given, "--json", "s.json")
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "s.json").read_text())["metrics"]
    assert m["time_to_target_s"] is None
    assert isinstance(m["rmse_total_mpa"], float)
    assert "time_to_target_s n/a" in r.stdout


def test_pedal_step_figures_stay_null(ehctl, tmp_path, given):
    r = ehctl("sim", "ehb-pedal", *given, "--json", "s.json")
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "s.json").read_text())["metrics"]
    for key in ("time_to_target_s", "rise_time_10_90_s", "overshoot_mpa", "steady_state_error_mpa"):
        assert m[key] is None, key
    assert isinstance(m["rmse_mpa"], float)


def test_hil_duration_shorter_than_a_tick_is_bad_usage(ehctl):
    for duration in ("1e-7", "0.0004"):
        r = ehctl("hil", "--scenario", "ehb-rect", "--duration", duration)
        assert r.returncode == 2, (duration, r.stderr)
        assert "shorter than one 1 ms tick" in r.stderr, r.stderr


def test_hil_duration_not_finite_is_bad_usage(ehctl):
    for duration in ("inf", "-1", "nan"):
        r = ehctl("hil", "--scenario", "ehb-rect", "--duration", duration)
        assert r.returncode == 2, (duration, r.stderr)
