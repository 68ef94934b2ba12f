"""The HIL bridge's real processes (issue 5 acceptance), each test inside its own
network namespace: lockstep equals `ehctl sim`, the watchdog on kill -9 and restart,
hostile traffic counted and survived, NaN never reaching the motor, and a third-party
Python client (PyPI `lcm` + the generated types) driving plant_node."""
import json
import os
import re
import signal
import subprocess
import time

import pytest

from conftest import kill_9_and_restart_controller, read_json, wait_ready


def metric_lines(text):
    keep = ("scenario", "controller", "friction_comp", "scalar", "seed", "rmse", "max_abs",
            "time_to", "rise_time", "overshoot", "steady_state")
    return [l for l in text.splitlines() if l.startswith(keep)]


@pytest.mark.parametrize("scenario", ["ehb-rect", "ehb-step", "ehb-pedal"])
def test_lockstep_hil_equals_sim_to_every_printed_digit(ehctl, tmp_path, scenario):
    hil = ehctl("hil", "--scenario", scenario, "--mode", "lockstep", "--seed", "3",
                "--summary", tmp_path / "hil.json")
    assert hil.returncode == 0, hil.stderr
    sim = ehctl("sim", scenario, "--scalar", "float", "--seed", "3", "--json", tmp_path / "sim.json")
    assert sim.returncode == 0, sim.stderr
    assert metric_lines(hil.stdout) == metric_lines(sim.stdout)
    h, s = read_json(tmp_path / "hil.json"), read_json(tmp_path / "sim.json")
    assert h["metrics"] == s["metrics"]  # the JSON numbers too, all 17 digits
    assert h["deadline_misses"] == 0 and h["watchdog_trips"] == 0 and h["rejected_messages"] == 0
    assert h["ticks"] == {"ehb-rect": 1500, "ehb-step": 5000, "ehb-pedal": 4500}[scenario]
    assert set(h["rtt_us"]) == {"p50", "p99", "p999", "max"}
    # ehctl hil removed its namespace: none ehctl-<pid> is left whose pid has ended
    # (another `ehctl hil` may be running on the same host)
    ns = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    leaked = [n for n in re.findall(r"\behctl-(\d+)\b", ns) if not os.path.exists(f"/proc/{n}")]
    assert not leaked, ns


@pytest.mark.parametrize("flags", [("--controller", "pid"), ("--friction-comp", "off"),
                                   ("--controller", "pid", "--friction-comp", "off"),
                                   ("--controller", "fuzzy")])
def test_lockstep_hil_equals_sim_with_controller_and_friction_comp(ehctl, tmp_path, flags):
    hil = ehctl("hil", "--scenario", "ehb-rect", "--mode", "lockstep", "--seed", "2", *flags,
                "--summary", tmp_path / "hil.json")
    assert hil.returncode == 0, hil.stderr
    sim = ehctl("sim", "ehb-rect", "--scalar", "float", "--seed", "2", *flags,
                "--json", tmp_path / "sim.json")
    assert sim.returncode == 0, sim.stderr
    assert metric_lines(hil.stdout) == metric_lines(sim.stdout)
    h, s = read_json(tmp_path / "hil.json"), read_json(tmp_path / "sim.json")
    assert h["metrics"] == s["metrics"]
    assert (h["controller"], h["friction_comp"]) == (s["controller"], s["friction_comp"])
    # and it is not the default chain's result
    default = ehctl("sim", "ehb-rect", "--scalar", "float", "--seed", "2", "--json",
                    tmp_path / "default.json")
    assert default.returncode == 0 and read_json(tmp_path / "default.json")["metrics"] != h["metrics"]


def test_hil_bad_input_exits_2(ehctl):
    r = ehctl("hil", "--set", "plant.nope=1")
    assert r.returncode == 2 and "plant.nope" in r.stderr
    r = ehctl("hil", "--scenario", "ehb-nope")
    assert r.returncode == 2
    for bad in (("--controller", "mpc"), ("--friction-comp", "steady")):
        r = ehctl("hil", *bad)
        assert r.returncode == 2, (bad, r.stderr)


def test_kill_9_controller_gives_backup_within_watchdog_and_restart_gives_active(netns, tmp_path):
    # braking: the pedal is pressed from 0.2 s on
    # braking under the pedal runs brake-by-wire (mode 1), as in `ehctl sim`
    kill_9_and_restart_controller(netns, tmp_path, "ehb-pedal", "ehb", kill_after_s=1.2,
                                  working_mode=1)


def test_hostile_traffic_is_counted_and_ignored(netns, tmp_path, host_stalls):
    # Both nodes at SCHED_FIFO, as a HIL run has them (test_hil_hostile.py too): the
    # injector and the test itself then cannot take the controller's CPU.
    controller = netns.node("controller_node", "--scenario", "ehb-rect", "--rt",
                            "--summary", tmp_path / "controller.json")
    injector = netns.agent("inject", 1.0)
    wait_ready(injector)
    with host_stalls() as stalls:
        plant = netns.node("plant_node", "--scenario", "ehb-rect", "--mode", "realtime", "--rt",
                           "--summary", tmp_path / "plant.json")
        out, err = plant.communicate(timeout=20)
    assert plant.returncode == 0, err
    sent = json.loads(injector.communicate(timeout=10)[0].splitlines()[-1])
    netns.stop(controller)
    assert controller.returncode == 0
    p, c = read_json(tmp_path / "plant.json"), read_json(tmp_path / "controller.json")
    assert sent["command"]["garbage"] > 50
    assert p["rejected"]["garbage"] == sent["command"]["garbage"]
    # The injector holds the run's key, so it is a second sender on each channel: a
    # message of its that arrives after a newer one of the node's (or the reverse) is
    # refused as replayed (its freshness is spent) before the seq gate sees it.
    pr, cr = p["rejected"], c["rejected"]
    assert pr["stale"] + pr["out_of_order"] + pr["replayed"] >= (
        sent["command"]["stale"] + sent["command"]["out_of_order"])
    assert pr["unauthenticated"] == 0 and cr["unauthenticated"] == 0
    assert c["rejected"]["garbage"] == sent["sensors"]["garbage"]
    assert cr["stale"] + cr["replayed"] >= sent["sensors"]["stale"]
    assert c["faults"] == 0  # the NaN in the stale samples never reached the chain
    # Timing is not the point here (and is measured by the HIL summary, not by tests):
    # only "most ticks were answered" is asserted, leaving out the misses that a host
    # stall explains (host_stall_monitor: a VM's vCPU taken away by the hypervisor).
    assert p["ticks"] == 1500 and len(stalls.unexplained_misses(p)) < 750, stalls.describe()


def test_nan_sensor_values_never_reach_the_motor_command(netns):
    controller = netns.node("controller_node", "--scenario", "ehb-rect")
    agent = netns.agent("nan", 200)
    wait_ready(agent)
    result = json.loads(agent.communicate(timeout=30)[0].splitlines()[-1])
    netns.stop(controller)
    commands = {int(k): v for k, v in result["commands"].items()}
    bad = {int(k) for k in result["bad"]}
    assert len(commands) == 200 and len(bad) == 50
    for seq, c in commands.items():
        assert c["torque"] == c["torque"] and abs(c["torque"]) < 1e3, (seq, c)
        assert c["p_des"] == c["p_des"], (seq, c)
        assert c["fault"] == (seq in bad), (seq, c)
        if seq in bad:
            assert c["torque"] == 0.0


def test_third_party_python_client_drives_plant_node(netns, tmp_path, host_stalls):
    client = netns.agent("client", 2.5)
    wait_ready(client)
    with host_stalls() as stalls:
        plant = netns.node("plant_node", "--scenario", "ehb-rect", "--mode", "realtime", "--rt",
                           "--wait-controller", "0", "--summary", tmp_path / "plant.json")
        out, err = plant.communicate(timeout=20)
    assert plant.returncode == 0, err
    got = json.loads(client.communicate(timeout=10)[0].splitlines()[-1])
    p = read_json(tmp_path / "plant.json")
    assert got["sensors"] == 1500
    # the Python client answers most ticks (no timing claim; host stalls left out)
    assert len(stalls.unexplained_misses(p)) < 750, stalls.describe()
    # a late answer is stale (counted); nothing it sent was malformed
    assert p["rejected"]["garbage"] == p["rejected"]["invalid"] == p["rejected"]["duplicate"] == 0
    assert got["max_pressure"] > 3e6  # its commands moved the piston
