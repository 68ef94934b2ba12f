"""The CAN test rig inside a test's network namespace: ehctl-can-gateway on
udp_multicast, controller_node --can, plant_node in realtime, and the python-can
"vehicle" (can_vehicle.py); optionally lcm-logger and `python -m can.logger` on the
same run. Every process is started here and stopped by PID."""
import json
import subprocess
import signal
import sys
import time
from pathlib import Path

from conftest import BRIDGE, URL

HERE = Path(__file__).resolve().parent
GATEWAY = BRIDGE / "python" / "ehctl_can_gateway.py"
VEHICLE = HERE / "can_vehicle.py"
CHANNEL = "239.74.163.2"
SCENARIO = "ehb-can-aeb"


def _wait_line(p, text, timeout=15.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        line = p.stdout.readline()
        if text in line:
            return
        if not line and p.poll() is not None:
            raise AssertionError(f"exited before '{text}': {p.stderr.read()}")
    raise AssertionError(f"no '{text}' within {timeout} s")


def fifo():
    """`chrt -f 40` where permitted: on a loaded host the Python processes of the chain
    (gateway, vehicle, loggers) must not be descheduled for the 50 ms of the timeout."""
    ok = subprocess.run(["chrt", "-f", "40", "true"], capture_output=True).returncode == 0
    return ["chrt", "-f", "40"] if ok else []


def run(netns, tmp_path, vehicle_args, plant_seconds=20, lcm_log=None, blf=None):
    """Returns (vehicle JSON, controller summary, gateway counts)."""
    procs = {}
    prio = fifo()
    if lcm_log:
        procs["lcm_logger"] = netns.popen(*prio, "lcm-logger", "-f", "-q", f"--lcm-url={URL}",
                                          "-c", "EHCTL_CAN_.*", lcm_log)
    if blf:
        procs["can_logger"] = netns.popen(*prio, sys.executable, "-u", "-m", "can.logger", "-i",
                                          "udp_multicast", "-c", CHANNEL, "-f", blf)
        _wait_line(procs["can_logger"], "Connected to")
    gw = netns.popen(*prio, sys.executable, GATEWAY, "--lcm-url", URL, "--bus", f"udp_multicast:{CHANNEL}")
    _wait_line(gw, "ready")
    # A 4 MiB receive buffer: the flood test sends 10 000 frames/s through LCM.
    ctl = netns.popen(BRIDGE / "controller_node", "--lcm-url", URL + "&recv_buf_size=4194304",
                      "--key-file", netns.key_file, "--scenario", SCENARIO, "--can", "--rt",
                      "--summary", tmp_path / "controller.json")
    vehicle = netns.popen(*prio, sys.executable, VEHICLE, *vehicle_args, "--channel", CHANNEL)
    time.sleep(0.5)  # the vehicle's bus and the controller subscribed
    plant = netns.node("plant_node", "--scenario", SCENARIO, "--mode", "realtime", "--rt",
                       "--duration", plant_seconds, "--summary", tmp_path / "plant.json")
    v_out, v_err = vehicle.communicate(timeout=60)
    assert vehicle.returncode == 0, v_err
    # the vehicle is done: no need to run out the duration. Interrupted, plant_node
    # exits 1 after writing its summary; anything else is a failure.
    _, p_err = netns.stop(plant)
    assert plant.returncode in (0, 1), p_err
    assert "interrupted" in json.loads((tmp_path / "plant.json").read_text())
    time.sleep(0.1)
    assert ctl.poll() is None, "controller_node died: " + ctl.stderr.read()
    assert gw.poll() is None, "the gateway died: " + gw.stderr.read()
    _, c_err = netns.stop(ctl)
    assert ctl.returncode == 0, c_err
    g_out, g_err = netns.stop(gw)
    assert gw.returncode == 0, g_err
    for p in procs.values():
        netns.stop(p, timeout=10)
    controller = json.loads((tmp_path / "controller.json").read_text())
    return json.loads(v_out.splitlines()[-1]), controller, json.loads(g_out.splitlines()[-1])
