"""ehb-failsafe in the HIL (issue 11): the controller dies mid-pedal and the driver brakes
on. Lockstep, for each scripted fault (silence, fault = true, NaN commands), equals
`ehctl sim --scalar float` to every digit and meets the acceptance; realtime, the
controller_node is killed with SIGKILL mid-pedal inside a private network namespace:
the plant reports backup within the watchdog time and its figures meet the acceptance
(backup within 5 ticks, p_m within 5 % of the backup relation while the driver brakes,
below 0.05 MPa 300 ms after the release)."""
import json
import signal
import time

import pytest

from conftest import read_json, wait_ready

FAILSAFE = ("ticks_to_backup", "backup_pressure_error_pct", "residual_pressure_mpa")


def meets_acceptance(m):
    assert m["ticks_to_backup"] == 5, m
    assert m["backup_pressure_error_pct"] < 5.0, m
    assert m["residual_pressure_mpa"] < 0.05, m


@pytest.mark.parametrize("fault", ["silent", "fault_flag", "non_finite"])
def test_lockstep_failsafe_equals_sim_and_meets_the_acceptance(ehctl, tmp_path, fault):
    flags = ("--set", f"scenario.fault={fault}", "--seed", "4")
    hil = ehctl("hil", "--scenario", "ehb-failsafe", "--mode", "lockstep", *flags,
                "--summary", tmp_path / "hil.json", timeout=180)
    assert hil.returncode == 0, hil.stderr
    sim = ehctl("sim", "ehb-failsafe", "--scalar", "float", *flags, "--json", tmp_path / "sim.json")
    assert sim.returncode == 0, sim.stderr
    h, s = read_json(tmp_path / "hil.json"), read_json(tmp_path / "sim.json")
    assert h["metrics"] == s["metrics"]  # all 17 digits
    meets_acceptance(h["metrics"])
    assert h["ticks"] == 2600 and h["watchdog_trips"] == 1
    after_fault = 2600 - 1000  # from the fault at 1.0 s on, no command is applied
    if fault == "silent":
        assert h["deadline_misses"] == after_fault
    elif fault == "non_finite":
        assert h["rejected"]["plant"]["invalid"] == after_fault
    else:
        assert h["deadline_misses"] == 0 and h["rejected_messages"] == 0


def test_realtime_kill_9_of_the_controller_mid_pedal_gives_backup_and_the_driver_brakes(
        netns, tmp_path, host_stalls):
    watcher = netns.agent("watch", 4.5)
    wait_ready(watcher)
    # No scripted fault: the SIGKILL is the fault.
    common = ("--scenario", "ehb-failsafe", "--set", "scenario.fault=none")
    # Both nodes at SCHED_FIFO, as `ehctl hil --rt` runs them (kill_9_and_restart_controller
    # in conftest.py says why).
    controller = netns.node("controller_node", *common, "--rt")
    with host_stalls() as stalls:
        plant = netns.node("plant_node", *common, "--mode", "realtime", "--rt", "--progress",
                           "--watchdog-ticks", "5", "--summary", tmp_path / "plant.json")
        # Progress comes every 260 ticks; kill after the third line: t ≈ 0.78 s, the
        # driver holding 60 mm of pedal.
        ticks_seen = 0
        while ticks_seen < 3:
            line = plant.stderr.readline()
            assert line, "plant_node ended before the kill"
            ticks_seen += line.startswith("[plant] tick")
        # The kill happened between these two times (kill_9_and_restart_controller in
        # conftest.py says why both).
        t_kill = time.monotonic()
        controller.send_signal(signal.SIGKILL)
        t_killed = time.monotonic()
        controller.wait()
        out, err = plant.communicate(timeout=20)
    assert plant.returncode == 0, err
    seen = json.loads(watcher.communicate(timeout=10)[0].splitlines()[-1])
    backup = [s for s in seen["status"] if s["t"] >= t_kill and s["mode"] == 3]
    assert backup, "no backup status after kill -9"
    summary = read_json(tmp_path / "plant.json")
    assert summary["final_mode"] == "backup" and summary["watchdog_trips"] >= 1
    # timing: a host stall longer than the watchdog trips it before the kill
    stalls.skip_unless_quiet(4, "backup within the watchdog time of the kill")
    meets_acceptance(summary["metrics"])
    assert backup[0]["tripped"] and backup[0]["since"] == 5
    assert backup[0]["t"] - t_killed < 0.05, "backup later than the watchdog time (5 ms) + slack"
