"""The HIL bridge serving the DC-motor servo (dcm-step), each run in its own network
namespace (`ehctl hil` makes one per run): lockstep equals `ehctl sim --scalar float`
to every digit, with and without friction compensation, and `ehctl hil` refuses what
`ehctl sim` refuses. (The fail-safe and corrupted samples: bridge_test, Dcm*, over
memq://.)"""
import pytest

from conftest import read_json
from test_hil_processes import metric_lines

METRICS = {"rmse_rad", "rmse_total_rad", "max_abs_error_rad", "time_to_target_s",
           "rise_time_10_90_s", "overshoot_rad", "steady_state_error_rad"}


@pytest.mark.parametrize("flags", [
    (),
    # off, and --set reaching both nodes (the plant's true friction)
    ("--friction-comp", "off", "--set", "plant.friction.scale=1.5"),
])
def test_dcm_lockstep_hil_equals_sim_to_every_printed_digit(ehctl, tmp_path, flags):
    hil = ehctl("hil", "--scenario", "dcm-step", "--mode", "lockstep", "--seed", "2", *flags,
                "--summary", tmp_path / "hil.json")
    assert hil.returncode == 0, hil.stderr
    sim = ehctl("sim", "dcm-step", "--scalar", "float", "--seed", "2", *flags,
                "--json", tmp_path / "sim.json")
    assert sim.returncode == 0, sim.stderr
    assert metric_lines(hil.stdout) == metric_lines(sim.stdout)
    h, s = read_json(tmp_path / "hil.json"), read_json(tmp_path / "sim.json")
    assert set(h["metrics"]) == METRICS
    assert h["metrics"] == s["metrics"]  # the JSON numbers too, all 17 digits
    assert (h["controller"], h["friction_comp"]) == (s["controller"], s["friction_comp"])
    assert h["deadline_misses"] == 0 and h["watchdog_trips"] == 0 and h["rejected_messages"] == 0
    assert h["ticks"] == 2501  # t = 0 .. 2.5 s inclusive, as sim samples it


def test_dcm_hil_bad_combinations_exit_2_with_sims_message(ehctl):
    for bad, says in [(("--controller", "smc"), "--controller smc"),
                      (("--friction-comp", "dynamic"), "--friction-comp dynamic"),
                      (("--set", "plant.inductance=0"), "plant.inductance")]:
        r = ehctl("hil", "--scenario", "dcm-step", *bad)
        assert r.returncode == 2 and says in r.stderr, (bad, r.stderr)
        s = ehctl("sim", "dcm-step", *bad)
        assert s.returncode == 2 and says in s.stderr, (bad, s.stderr)
