"""Record and replay (issue 5 item 6): `ehctl hil --log` records a run with lcm-logger;
lcm-logplayer replays its sensor channel into a fresh controller_node inside the test's
own network namespace; bridge/python/hil_log.py (PyPI `lcm` + the generated types)
reads both logs and plots one to PNG, and does the same for a recorded EHS run
(ehs-square), telling the plant by the log's channels."""
import json
import math
import os
import struct
import subprocess
import sys
import time
from pathlib import Path

import lcm
import pytest

from conftest import BRIDGE, URL

# A large receive buffer for the logger and the controller of the replay (capped by
# net.core.rmem_max): lcm-logplayer sends as fast as the lockstep run was recorded.
BIG_URL = URL + "&recv_buf_size=4194304"

HERE = Path(__file__).resolve().parent
TOOL = HERE.parent / "hil_log.py"
sys.path.insert(0, str(HERE.parent))
import hil_log  # noqa: E402


def most(ticks):
    """At least 95 % of a lockstep run's samples (see the replay test for why not all):
    lockstep runs as fast as the nodes go, and a logger descheduled for a few ms by
    hypervisor steal lost up to 2 % of the datagrams on this VM."""
    return math.ceil(0.95 * ticks)


EHB_RECT_TICKS = 1500
MOST = most(EHB_RECT_TICKS)  # 1425
# ehs-square for 3 s samples t = 0 … 3 s inclusive, as `ehctl sim` does
EHS_TICKS = 3001


def first_gap(by_seq, ticks):
    """The first seq missing from a log's samples (a controller fed from the log is
    deterministic only up to there)."""
    return next((k for k in range(ticks) if k not in by_seq), ticks)


def try_read(path):
    try:
        return hil_log.HilLog(path, BRIDGE / "python")
    except Exception:  # the logger may be half-way through an event
        return None


def command_fields(c):
    return (c.seq, c.utime, c.motor_torque_nm, c.pressure_desired_pa, c.friction_estimate_nm,
            bool(c.fault))


def record(directory, scenario, ticks, *args):
    """One lockstep run of `scenario` recorded by `ehctl hil --log`: (path, HilLog)."""
    from conftest import EHCTL
    # A lockstep run sends its messages as fast as the nodes go; a logger descheduled
    # by hypervisor steal can lose a burst of them (28 % once on this VM). That is the
    # logger's loss, not the bridge's: record again, up to 3 times.
    for attempt in range(3):
        path = directory / f"{scenario}-{attempt}.lcmlog"
        r = subprocess.run([str(EHCTL), "hil", "--scenario", scenario, "--mode", "lockstep",
                            *args, "--log", str(path)], capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        log = hil_log.HilLog(path, BRIDGE / "python")
        if (len(log.sensors_by_seq()) >= most(ticks) and len(log.commands_by_seq()) >= most(ticks)
                and first_gap(log.sensors_by_seq(), ticks) >= 150):
            break
    return path, log


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """One lockstep run of ehb-rect per controller, recorded by `ehctl hil --log`."""
    cache = {}

    def get(controller):
        if controller not in cache:
            cache[controller] = record(
                tmp_path_factory.mktemp(f"rec-{controller}"), "ehb-rect", EHB_RECT_TICKS,
                *(["--controller", controller] if controller != "smc" else []))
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
    # the recorded run's key, kept beside its log by `ehctl hil --log`
    key_file = Path(str(rec_path) + ".key")
    assert key_file.stat().st_mode & 0o777 == 0o600
    controller_proc = netns.popen(BRIDGE / "controller_node", "--lcm-url", BIG_URL,
                                  "--key-file", key_file, "--scenario", "ehb-rect", "--rt", *args)
    # both are up once the logger has written the controller's heartbeat
    give_up = time.monotonic() + 10
    while time.monotonic() < give_up:
        log = try_read(replay_path) if replay_path.exists() else None
        if log is not None and log.controller_status:
            break
        time.sleep(0.05)
    else:
        pytest.fail("no controller heartbeat in the replay log")

    # in lockstep: each sample waits for its command (sent again if a datagram was lost),
    # so the controller sees every sample the recording holds, in order
    player = netns.popen(sys.executable, TOOL, "--types", BRIDGE / "python", "replay", rec_path,
                         "--key-file", key_file, "--lcm-url", URL, "--lockstep")
    out, err = player.communicate(timeout=60)
    assert player.returncode == 0, err
    played = json.loads(out.splitlines()[-1])
    assert played["sent"] == len(rec_sensors) and played["answered"] == len(rec_sensors), played
    time.sleep(0.3)
    netns.stop(controller_proc)
    assert controller_proc.returncode == 0, controller_proc.stderr
    netns.stop(logger)

    replay = hil_log.HilLog(replay_path, BRIDGE / "python")
    sensors, commands = replay.sensors_by_seq(), replay.commands_by_seq()
    # the replay logger may lose a datagram (see above); what it holds must match
    assert set(sensors) <= set(rec_sensors) and len(sensors) >= MOST
    assert set(commands) <= set(rec_sensors) and len(commands) >= MOST, replay.summary()["unanswered"]
    for k in commands:
        assert commands[k][1].utime == rec_sensors[k][1].utime
    # the same samples give the same commands, to the last bit, up to the recording's
    # first gap (past it, the recorded controller saw a sample this one never got)
    compared = [k for k in range(first_gap(rec_sensors, 1500))
                if k in commands and k in rec_commands]
    assert len(compared) >= 100
    mismatched = [k for k in compared
                  if command_fields(commands[k][1]) != command_fields(rec_commands[k][1])]
    assert not mismatched, (len(mismatched), mismatched[:5])
    assert max(abs(c.motor_torque_nm) for _, c in replay.commands) > 1.0  # it did brake


def run_tool(*args):
    return subprocess.run([sys.executable, TOOL, "--types", BRIDGE / "python", *map(str, args)],
                          capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, MPLBACKEND="Agg"))


def assert_plots_to_png(log_path, png):
    r = run_tool("plot", log_path, "--out", png)
    assert r.returncode == 0, r.stderr
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    assert width >= 800 and height >= 600 and len(data) > 20000


def summary_of(log_path, plant, sensors_channel, ticks, json_path):
    """`hil_log.py summary --json` of a recorded lockstep run of `ticks` ticks, checked:
    up to 5 % of the datagrams may have escaped the logger (see above)."""
    r = run_tool("summary", log_path, "--json", json_path)
    assert r.returncode == 0, r.stderr
    s = json.loads(json_path.read_text())
    assert s["plant"] == plant
    assert most(ticks) <= s["sensor_samples"] <= ticks and s["answered"] >= most(ticks)
    assert len(s["unanswered"]) <= ticks - most(ticks)
    assert most(ticks) <= s["channels"][sensors_channel] <= ticks
    assert s["logger_latency_us"]["count"] >= most(ticks) and s["plant_rtt_us"]["count"] > 100
    return s


def test_plot_log_to_png(tmp_path, recorded):
    rec_path, _ = recorded("smc")
    assert_plots_to_png(rec_path, tmp_path / "hil.png")
    summary_of(rec_path, "ehb", "EHCTL_EHB_SENSORS", EHB_RECT_TICKS, tmp_path / "s.json")


def ehs_square_command_n(utime):
    """Paper B's square force command as ehs-square runs it: 300 N, and 3000 N on the
    second half of every 6 s period (it starts low); utime in µs, exact."""
    high = utime >= 3_000_000 and (utime - 3_000_000) % 6_000_000 < 3_000_000
    return 3000.0 if high else 300.0


def test_ehs_log_summary_and_plot(tmp_path):
    path, log = record(tmp_path, "ehs-square", EHS_TICKS, "--duration", "3")
    s = summary_of(path, "ehs", "EHCTL_EHS_SENSORS", EHS_TICKS, tmp_path / "s.json")
    assert not {"EHCTL_EHB_SENSORS", "EHCTL_EHB_COMMAND"} & set(s["channels"])
    assert s["undecodable"] == 0 and s["final_mode"] == 0 and s["watchdog_trips"] == 0

    # what can be checked without the plant model: the samples are ticks of 1 ms
    # carrying the scenario's force command, and each command echoes its sample and
    # fed back (p1 − p2)·A of exactly that sample (A: the annulus of paper B's bore
    # 40 mm, rod 28 mm; the controller computes in float)
    area = math.pi / 4 * (0.040 ** 2 - 0.028 ** 2)
    sensors, commands = log.sensors_by_seq(), log.commands_by_seq()
    assert set(sensors) <= set(range(EHS_TICKS)) and set(commands) <= set(range(EHS_TICKS))
    assert len(log.commands) == len(commands)  # no sample answered twice
    for k, (_, m) in sensors.items():
        assert m.utime == 1000 * k
        assert (m.force_command_n, m.force_command_rate_n_s) == (ehs_square_command_n(m.utime), 0)
    assert {m.force_command_n for _, m in sensors.values()} == (
        {300.0, 3000.0} if EHS_TICKS - 1 in sensors else {300.0})  # high from t = 3 s
    for k, (_, c) in commands.items():
        assert c.utime == 1000 * k and not c.fault and -1 <= c.valve_command <= 1
        if k in sensors:
            m = sensors[k][1]
            assert c.pressure_force_n == pytest.approx((m.p1_pa - m.p2_pa) * area, abs=0.05), k
    assert max(abs(c.valve_command) for _, c in log.commands) > 0.01  # it did move the valve

    assert_plots_to_png(path, tmp_path / "ehs.png")


def test_log_tool_rejects_a_missing_or_foreign_file(tmp_path):
    bad = tmp_path / "not.lcmlog"
    bad.write_bytes(b"this is not an LCM log")
    for path in (bad, tmp_path / "missing.lcmlog"):
        r = run_tool("summary", path)
        assert r.returncode == 2, (r.returncode, r.stderr)
        assert str(path.name) in r.stderr


def test_log_tool_rejects_a_log_of_no_known_plant(tmp_path):
    """A valid LCM log with neither the EHB's nor the EHS's sensor or command channel
    (here: a controller status only) is bad input for summary and plot alike."""
    types = hil_log._import_types(BRIDGE / "python")
    path = tmp_path / "status-only.lcmlog"
    log = lcm.EventLog(str(path), "w")
    status = types.lcmt_controller_status()
    status.mac = bytes(16)
    log.write_event(0, "EHCTL_CONTROLLER_STATUS", status.encode())
    log.close()
    for args in (("summary", path), ("plot", path, "--out", tmp_path / "x.png")):
        r = run_tool(*args)
        assert r.returncode == 2, (args, r.returncode, r.stderr)
        assert path.name in r.stderr and "EHCTL_EHS_SENSORS" in r.stderr, r.stderr
    assert not (tmp_path / "x.png").exists()
