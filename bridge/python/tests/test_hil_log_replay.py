"""Record and replay (issue 5 item 6): `ehctl hil --log` records a run with lcm-logger;
lcm-logplayer replays its sensor channel into a fresh controller_node inside the test's
own network namespace; bridge/python/hil_log.py (PyPI `lcm` + the generated types)
reads both logs and plots one to PNG."""
import json
import os
import struct
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import BRIDGE, URL

# A large receive buffer for the logger and the controller of the replay (capped by
# net.core.rmem_max): lcm-logplayer sends as fast as the lockstep run was recorded.
BIG_URL = URL + "&recv_buf_size=4194304"

HERE = Path(__file__).resolve().parent
TOOL = HERE.parent / "hil_log.py"
sys.path.insert(0, str(HERE.parent))
import hil_log  # noqa: E402



# At least 95 % of ehb-rect's 1500 samples (see the replay test for why not all):
# lockstep runs as fast as the nodes go, and a logger descheduled for a few ms by
# hypervisor steal lost up to 2 % of the datagrams on this VM.
MOST = 1425

def try_read(path):
    try:
        return hil_log.HilLog(path, BRIDGE / "python")
    except Exception:  # the logger may be half-way through an event
        return None


def command_fields(c):
    return (c.seq, c.utime, c.motor_torque_nm, c.pressure_desired_pa, c.friction_estimate_nm,
            bool(c.fault))


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """One lockstep run per controller, recorded by `ehctl hil --log`."""
    from conftest import EHCTL
    cache = {}

    def get(controller):
        if controller not in cache:
            # A lockstep run sends its 3000 messages as fast as the nodes go; a logger
            # descheduled by hypervisor steal can lose a burst of them (28 % once on this
            # VM). That is the logger's loss, not the bridge's: record again, up to 3 times.
            for attempt in range(3):
                path = tmp_path_factory.mktemp("rec") / f"{controller}-{attempt}.lcmlog"
                r = subprocess.run([str(EHCTL), "hil", "--scenario", "ehb-rect", "--mode",
                                    "lockstep",
                                    *(["--controller", controller] if controller != "smc" else []),
                                    "--log", str(path)], capture_output=True, text=True, timeout=120)
                assert r.returncode == 0, r.stderr
                log = hil_log.HilLog(path, BRIDGE / "python")
                if len(log.sensors_by_seq()) >= MOST and len(log.commands_by_seq()) >= MOST:
                    break
            cache[controller] = (path, log)
        return cache[controller]
    return get


@pytest.mark.parametrize("controller", ["smc", "pid"])
def test_replayed_sensors_give_the_recorded_commands(netns, tmp_path, recorded, controller):
    rec_path, rec = recorded(controller)
    # The recording holds (nearly) every sample of ehb-rect and its command. lcm-logger
    # is a UDP multicast receiver: on a VM with hypervisor steal time it can lose a few
    # datagrams in a burst, so up to 5 % may be missing; everything present must match.
    assert rec.undecodable == 0
    rec_sensors, rec_commands = rec.sensors_by_seq(), rec.commands_by_seq()
    assert set(rec_sensors) <= set(range(1500)) and len(rec_sensors) >= MOST
    assert set(rec_commands) <= set(range(1500)) and len(rec_commands) >= MOST

    replay_path = tmp_path / "replay.lcmlog"
    # SCHED_FIFO as `ehctl hil --log` runs it: LCM's subscription queue holds 30 messages
    logger = netns.popen("chrt", "-f", "50", "lcm-logger", "-f", "--flush-interval=10", f"--lcm-url={BIG_URL}",
                         replay_path)
    args = ["--controller", controller] if controller != "smc" else []
    controller_proc = netns.popen(BRIDGE / "controller_node", "--lcm-url", BIG_URL,
                                  "--scenario", "ehb-rect", "--rt", *args)
    # both are up once the logger has written the controller's heartbeat
    give_up = time.monotonic() + 10
    while time.monotonic() < give_up:
        log = try_read(replay_path) if replay_path.exists() else None
        if log is not None and log.controller_status:
            break
        time.sleep(0.05)
    else:
        pytest.fail("no controller heartbeat in the replay log")

    # at half the recorded pace; what the lockstep run took, twice
    player = netns.popen("lcm-logplayer", f"--lcm-url={URL}", "--speed=0.5",
                         "--regexp=^EHCTL_SENSORS$", rec_path)
    out, err = player.communicate(timeout=60)
    assert player.returncode == 0, err
    time.sleep(0.3)
    netns.stop(controller_proc)
    assert controller_proc.returncode == 0, controller_proc.stderr
    netns.stop(logger)

    replay = hil_log.HilLog(replay_path, BRIDGE / "python")
    sensors, commands = replay.sensors_by_seq(), replay.commands_by_seq()
    assert set(sensors) <= set(rec_sensors) and len(sensors) >= MOST
    # the controller answered the replayed samples, echoing their seq (and utime); a
    # datagram lost on the way is allowed for (see above), a wrong answer is not
    # (the replay logger may miss a sample the controller did get, and the reverse)
    assert set(commands) <= set(rec_sensors) and len(commands) >= MOST, replay.summary()["unanswered"]
    assert len(replay.commands) == len(commands)  # no sample answered twice
    for k in commands:
        assert commands[k][1].utime == rec_sensors[k][1].utime
    # lockstep: the same samples give the same commands, to the last bit (a controller
    # is deterministic only if it saw every sample before k; compare up to the first gap)
    first_gap = next((k for k in range(1500) if k not in sensors or k not in rec_sensors), 1500)
    compared = [k for k in range(first_gap) if k in commands and k in rec_commands]
    assert len(compared) >= 100
    mismatched = [k for k in compared
                  if command_fields(commands[k][1]) != command_fields(rec_commands[k][1])]
    assert not mismatched, (len(mismatched), mismatched[:5])
    assert max(abs(c.motor_torque_nm) for _, c in replay.commands) > 1.0  # it did brake


def test_plot_log_to_png(tmp_path, recorded):
    rec_path, _ = recorded("smc")
    png = tmp_path / "hil.png"
    r = subprocess.run([sys.executable, TOOL, "--types", BRIDGE / "python", "plot", rec_path,
                        "--out", png], capture_output=True, text=True, timeout=120,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 0, r.stderr
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    assert width >= 800 and height >= 600 and len(data) > 20000

    r = subprocess.run([sys.executable, TOOL, "--types", BRIDGE / "python", "summary", rec_path,
                        "--json", tmp_path / "s.json"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "s.json").read_text())
    # up to 5 % of the datagrams may have escaped the logger (see above)
    assert MOST <= s["sensor_samples"] <= 1500 and s["answered"] >= MOST
    assert len(s["unanswered"]) <= 1500 - MOST
    assert MOST <= s["channels"]["EHCTL_SENSORS"] <= 1500
    assert s["logger_latency_us"]["count"] >= MOST and s["plant_rtt_us"]["count"] > 100


def test_log_tool_rejects_a_missing_or_foreign_file(tmp_path):
    bad = tmp_path / "not.lcmlog"
    bad.write_bytes(b"this is not an LCM log")
    for path in (bad, tmp_path / "missing.lcmlog"):
        r = subprocess.run([sys.executable, TOOL, "--types", BRIDGE / "python", "summary", path],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 2, (r.returncode, r.stderr)
        assert str(path.name) in r.stderr
