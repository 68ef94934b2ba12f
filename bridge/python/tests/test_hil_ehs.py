"""The HIL bridge serving paper B's EHS (ehs-sine, ehs-square), each process test in
its own network namespace: lockstep equals `ehctl sim --scalar float` to every digit,
the fail-safe (valve centre) on kill -9 of the controller and active again on its
restart, and `ehctl hil` refusing the combinations `ehctl sim` refuses. (NaN samples
never reaching the valve command: bridge_test, EhsControllerNode.*, over memq://.)"""
import pytest

from conftest import kill_9_and_restart_controller, read_json
from test_hil_processes import metric_lines


@pytest.mark.parametrize("scenario, flags", [
    ("ehs-sine", ("--controller", "pid", "--friction-comp", "dynamic")),
    ("ehs-sine", ("--controller", "fuzzy", "--friction-comp", "steady")),
    # off = none, as in sim; --set reaches both nodes (the plant's true friction)
    ("ehs-square", ("--controller", "smc", "--friction-comp", "off",
                    "--set", "plant.friction.scale=1.5")),
])
def test_ehs_lockstep_hil_equals_sim_to_every_printed_digit(ehctl, tmp_path, scenario, flags):
    hil = ehctl("hil", "--scenario", scenario, "--mode", "lockstep", "--seed", "2", *flags,
                "--summary", tmp_path / "hil.json")
    assert hil.returncode == 0, hil.stderr
    sim = ehctl("sim", scenario, "--scalar", "float", "--seed", "2", *flags,
                "--json", tmp_path / "sim.json")
    assert sim.returncode == 0, sim.stderr
    assert metric_lines(hil.stdout) == metric_lines(sim.stdout)
    h, s = read_json(tmp_path / "hil.json"), read_json(tmp_path / "sim.json")
    assert set(h["metrics"]) == {"rmse_n", "error_at_max_force_n", "max_abs_error_n"}
    assert h["metrics"] == s["metrics"]  # the JSON numbers too, all 17 digits
    assert (h["controller"], h["friction_comp"]) == (s["controller"], s["friction_comp"])
    assert h["deadline_misses"] == 0 and h["watchdog_trips"] == 0 and h["rejected_messages"] == 0
    assert h["ticks"] == 12001  # t = 0 .. 12 s inclusive, as sim samples it
    assert set(h["rtt_us"]) == {"p50", "p99", "p999", "max"}


def test_ehs_hil_bad_combinations_exit_2_with_sims_message(ehctl):
    for bad, says in [(("--scenario", "ehs-sine", "--friction-comp", "on"), "--friction-comp on"),
                      (("--scenario", "ehb-rect", "--friction-comp", "dynamic"),
                       "--friction-comp dynamic"),
                      (("--scenario", "ehs-square", "--controller", "mpc"), "--controller mpc"),
                      (("--scenario", "ehs-sine", "--set", "controller.nope=1"), "controller.nope")]:
        r = ehctl("hil", *bad)
        assert r.returncode == 2, (bad, r.stderr)
        assert says in r.stderr, (bad, r.stderr)
        s = ehctl("sim", *bad[1:2], *bad[2:])
        assert s.returncode == 2 and says in s.stderr, (bad, s.stderr)
    ok = ehctl("hil", "--scenario", "ehs-sine", "--controller", "fuzzy", "--duration", "0.2")
    assert ok.returncode == 0, ok.stderr


def test_ehs_kill_9_controller_centres_the_valve_and_restart_resumes(netns, tmp_path):
    summary = kill_9_and_restart_controller(netns, tmp_path, "ehs-sine", "ehs",
                                            kill_after_s=1.0)
    assert summary["scenario"] == "ehs-sine" and set(summary["metrics"]) == {
        "rmse_n", "error_at_max_force_n", "max_abs_error_n"}
