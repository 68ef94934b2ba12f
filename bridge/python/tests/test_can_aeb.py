"""Scenario ehb-can-aeb over CAN: a python-can "vehicle" sends the AEB request profile
(the one `ehctl sim ehb-can-aeb` runs offline) as E2E-protected BrakeRequest frames on
udp_multicast; ehctl-can-gateway hands them to controller_node --can; the plant runs
in realtime. The measured pressure in the EhbStatus frames must follow the request:
each step's delay (request sent -> status frame showing the pressure past the step's
midpoint) within the offline (= lockstep) delay + 2 CAN periods (one request period,
one status period). RMSE and delays are printed and written to
<build>/can-aeb-report.json. The same run is recorded by lcm-logger and by
`python -m can.logger` to BLF; both are decoded with cantools and must agree frame
for frame."""
import json
import subprocess
import sys
from pathlib import Path

import can
import cantools
import lcm
import numpy as np

import can_rig
from conftest import BUILD, EHCTL, REPO

DBC = REPO / "bridge" / "can" / "ehb.dbc"
PERIOD = 0.010
MODE_DRIVER, MODE_REQUEST = 1, 2


def _sim(tmp_path):
    csv = tmp_path / "sim.csv"
    r = subprocess.run([EHCTL, "sim", "ehb-can-aeb", "--scalar", "float", "--csv", csv],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    data = np.genfromtxt(csv, delimiter=",", names=True)
    return csv, data["t_s"], data["p_des_mpa"], data["p_m_measured_mpa"]


def _steps(profile):
    """(index, from, to) of every change in the 10 ms request profile."""
    return [(k, profile[k - 1], profile[k]) for k in range(1, len(profile))
            if profile[k] != profile[k - 1]]


def _crossing(t, p, t_step, p_from, p_to):
    mid = 0.5 * (p_from + p_to)
    beyond = (p >= mid) if p_to > p_from else (p <= mid)
    idx = np.nonzero((t >= t_step) & beyond)[0]
    assert idx.size, f"never past {mid} MPa after {t_step}"
    return t[idx[0]] - t_step


def _lcm_frames(path):
    out = {"EHCTL_CAN_RX": [], "EHCTL_CAN_TX": []}
    sys.path.insert(0, str(BUILD / "bridge" / "python"))
    from ehctl_lcm import lcmt_ehb_can_frame
    for ev in lcm.EventLog(str(path), "r"):
        if ev.channel in out:
            f = lcmt_ehb_can_frame.decode(ev.data)
            out[ev.channel].append((f.arbitration_id, bytes(f.data[:f.dlc])))
    return out


def _logs_agree(blf, lcm_log, tmp_path):
    # The BLF and the LCM log of the same run hold the same frames, in the same order
    # per identifier, and decode to the same signals.
    db = cantools.database.load_file(DBC)
    with can.BLFReader(str(blf)) as reader:
        on_bus = [(m.arbitration_id, bytes(m.data)) for m in reader]
    lcm_frames = _lcm_frames(lcm_log)
    for channel, frame_id in (("EHCTL_CAN_TX", 0x201), ("EHCTL_CAN_RX", 0x101)):
        bus_side = [d for i, d in on_bus if i == frame_id]
        lcm_side = [d for i, d in lcm_frames[channel] if i == frame_id]
        assert len(bus_side) > 100 and bus_side == lcm_side, (channel, len(bus_side), len(lcm_side))
        msg = db.get_message_by_frame_id(frame_id)
        assert [msg.decode(d) for d in bus_side] == [msg.decode(d) for d in lcm_side]

    # the standard tools: BLF -> candump log -> `cantools decode`
    log = tmp_path / "run.log"
    subprocess.run([sys.executable, "-m", "can.logconvert", blf, log], check=True,
                   capture_output=True)
    cantools_bin = Path(sys.executable).with_name("cantools")
    with open(log) as f:
        out = subprocess.run([cantools_bin, "decode", "--single-line", DBC], stdin=f,
                             capture_output=True, text=True, check=True).stdout
    assert out.count("EhbStatus(") == len([1 for i, _ in on_bus if i == 0x201])
    assert out.count("BrakeRequest(") == len([1 for i, _ in on_bus if i == 0x101])


def test_aeb_over_can_follows_the_request_and_the_logs_agree(netns, tmp_path, host_stalls):
    csv, t_sim, p_req_sim, p_meas_sim = _sim(tmp_path)
    lcm_log, blf = tmp_path / "run.lcmlog", tmp_path / "run.blf"
    with host_stalls() as stalls:
        v, ctl, gw = can_rig.run(netns, tmp_path, ["aeb", csv], lcm_log=lcm_log, blf=blf)
    # the vehicle listens a little after its last frame: past the 50 ms timeout the ECU
    # would rightly report the silence
    t_last_sent = max(f["t"] for f in v["sent"])
    status_all = v["status"]
    status = [s for s in status_all if s["t"] <= t_last_sent + 0.040]
    assert status and all(s["crc_ok"] for s in status_all)
    counters = [s["EhbSt_AliveCounter"] for s in status]
    assert all((b - a) % 15 == 1 for a, b in zip(counters, counters[1:])), "status frames lost"
    assert ctl["can"]["wrong_crc"] == ctl["can"]["wrong_counter"] == 0
    t0, profile = v["t_start"], v["profile_mpa"]
    # the scenario as documented: 3 MPa at 0.2 s, 9 MPa at 0.5 s, released at 1.3 s
    assert [(k, a, b) for k, a, b in _steps(profile)] == [(20, 0, 3), (50, 3, 9), (130, 9, 0)]
    _logs_agree(blf, lcm_log, tmp_path)

    # What follows is timing: a host that takes a CPU away for longer than the plant's
    # watchdog (5 ms) makes the plant fail safe and the request's timeout may fire.
    stalls.skip_unless_quiet(4, "pressure following and step delays over CAN")
    faults = [k for k in status[0] if k.startswith("EhbSt_Fault") or k == "EhbSt_UnknownIdSeen"]
    raised = [(round(s["t"] - v["t_start"], 3), k) for s in status for k in faults if s[k]]
    sent_t = np.array([f["t"] for f in v["sent"]])
    gaps = np.diff(sent_t)
    assert not raised, (f"fault bits in a clean run: {raised[:10]}; longest gap between the "
                        f"vehicle's frames {gaps.max():.3f} s at {sent_t[gaps.argmax()] - v['t_start']:.3f}")
    t = np.array([s["t"] for s in status]) - t0
    p = np.array([s["EhbSt_MeasuredPressure"] for s in status])
    mode = np.array([s["EhbSt_Mode"] for s in status])
    active = np.array([s["EhbSt_RequestActive"] for s in status])

    delays = []
    for k, p_from, p_to in _steps(profile):
        t_step = k * PERIOD
        d_sim = _crossing(t_sim, p_meas_sim, t_step, p_from, p_to)
        d_can = _crossing(t, p, t_step, p_from, p_to)
        delays.append({"t_step_s": t_step, "from_mpa": p_from, "to_mpa": p_to,
                       "lockstep_s": d_sim, "can_s": d_can, "extra_s": d_can - d_sim})
    # while the request is on, the ECU follows it; after the release, pedal only
    on = (t > 0.25) & (t < 1.3)
    assert np.all(mode[on] == MODE_REQUEST) and np.all(active[on])
    assert np.all(mode[t > 1.35] == MODE_DRIVER)

    window = (t >= 0) & (t <= t_sim[-1])
    p_lockstep = np.interp(t[window], t_sim, p_meas_sim)
    p_request = np.interp(t[window], np.arange(len(profile)) * PERIOD, profile)
    report = {
        "status_frames": len(status),
        "rmse_vs_lockstep_mpa": float(np.sqrt(np.mean((p[window] - p_lockstep) ** 2))),
        "rmse_vs_request_mpa": float(np.sqrt(np.mean((p[window] - p_request) ** 2))),
        "lockstep_rmse_vs_request_mpa": float(np.sqrt(np.mean(
            (p_meas_sim - np.interp(t_sim, np.arange(len(profile)) * PERIOD, profile)) ** 2))),
        "step_delays": delays,
        "controller_can": ctl["can"],
        "gateway": gw,
    }
    (BUILD / "can-aeb-report.json").write_text(json.dumps(report, indent=2) + "\n")
    print(json.dumps(report, indent=2))
    for d in delays:
        assert d["can_s"] <= d["lockstep_s"] + 2 * PERIOD, d
    assert report["rmse_vs_lockstep_mpa"] < 0.2



def test_ehctl_hil_can_runs_the_gateway_beside_the_nodes(tmp_path, host_stalls):
    """`ehctl hil --can udp_multicast:GROUP` starts the gateway in its own namespace
    (ehctl-<pid>); a vehicle joining that namespace drives the ECU over the bus."""
    import os
    import signal
    import time
    csv, _, _, _ = _sim(tmp_path)
    summary = tmp_path / "hil.json"
    env = dict(os.environ, EHCTL_PYTHON=sys.executable)
    with host_stalls() as stalls:
        hil = subprocess.Popen([EHCTL, "hil", "--scenario", "ehb-can-aeb", "--mode", "realtime",
                                "--rt", "--duration", "10", "--can", f"udp_multicast:{can_rig.CHANNEL}",
                                "--summary", summary], env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
        try:
            ns = Path(f"/run/netns/ehctl-{hil.pid}")
            end = time.monotonic() + 10
            def ready():  # created, mounted and routed (ehctl sets it up in steps)
                r = subprocess.run(["ip", "-n", ns.name, "route", "show"], capture_output=True,
                                   text=True)
                return r.returncode == 0 and "224.0.0.0/4" in r.stdout
            while not ready() and time.monotonic() < end and hil.poll() is None:
                time.sleep(0.02)
            assert ready(), hil.stderr.read() if hil.poll() is not None else "no namespace"
            vehicle = subprocess.run([*can_rig.fifo(), "ip", "netns", "exec", ns.name, sys.executable,
                                      can_rig.VEHICLE, "aeb", csv, "--channel", can_rig.CHANNEL],
                                     capture_output=True, text=True, timeout=60)
            assert vehicle.returncode == 0, vehicle.stderr
            out, err = hil.communicate(timeout=60)
            assert hil.returncode == 0, err
        finally:
            if hil.poll() is None:  # SIGINT first: ehctl removes its namespace on the way out
                hil.send_signal(signal.SIGINT)
                try:
                    hil.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    hil.kill()
                    hil.wait()
            subprocess.run(["ip", "netns", "del", f"ehctl-{hil.pid}"], capture_output=True)
    v = json.loads(vehicle.stdout.splitlines()[-1])
    s = json.loads(summary.read_text())
    assert s["can"]["used"] > 150 and s["can"]["wrong_crc"] == 0, s["can"]
    stalls.skip_unless_quiet(4, "the request held over CAN")
    held = [x for x in v["status"] if 0.7 < x["t"] - v["t_start"] < 1.25]
    assert held and all(x["EhbSt_Mode"] == MODE_REQUEST for x in held)
    assert all(abs(x["EhbSt_MeasuredPressure"] - 9.0) < 0.3 for x in held)
