"""A third-party LCM participant for the bridge tests, run inside the test's network
namespace (`ip netns exec`). It uses only the PyPI `lcm` package, the Python types
lcm-gen generated at build time (PYTHONPATH=<build>/bridge/python) and hil_auth.py.
With --key-file it signs what it sends with the run's key (a participant the run
trusts); without, its messages carry no valid MAC (a stranger on the bus).

  watch  SECONDS             record plant status and count sensor messages
  inject SECONDS             garbage, truncated, foreign-fingerprint, stale and
                             future messages on the command and sensor channels
  nan    COUNT               play the plant: samples with NaN/inf/out-of-range values
  client SECONDS             play the controller: answer each sample with a command
  hostile SECONDS --attack A the hostile-process suite's attacks (see hostile())

watch, inject and client count their SECONDS from the plant's first messages.
--plant ehb|ehs picks the channels (EHB by default). Prints 'ready' once subscribed,
then one JSON document at the end."""
import argparse
import json
import os
import random
import struct
import sys
import time
from pathlib import Path

import lcm
import ehctl_lcm as T

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import hil_auth  # noqa: E402

CONTROLLER_STATUS = "EHCTL_CONTROLLER_STATUS"
PLANTS = {
    "ehb": dict(sensors="EHCTL_EHB_SENSORS", command="EHCTL_EHB_COMMAND",
                status="EHCTL_EHB_PLANT_STATUS", sensors_type=T.lcmt_ehb_sensors,
                command_type=T.lcmt_ehb_command, status_type=T.lcmt_ehb_plant_status,
                fail_safe_mode=3),
    "ehs": dict(sensors="EHCTL_EHS_SENSORS", command="EHCTL_EHS_COMMAND",
                status="EHCTL_EHS_PLANT_STATUS", sensors_type=T.lcmt_ehs_sensors,
                command_type=T.lcmt_ehs_command, status_type=T.lcmt_ehs_plant_status,
                fail_safe_mode=1),
}


def ready():
    print("ready", flush=True)


def pump(lc, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        lc.handle_timeout(max(1, int((end - time.monotonic()) * 1000)))


def wait_for(lc, condition, give_up_s=60):
    """Handle messages until `condition()` holds. The agents' windows start at the
    plant's first messages, not at their own start: a plant node that first identifies
    its compensator (cold cache) starts seconds after them."""
    give_up = time.monotonic() + give_up_s
    while not condition() and time.monotonic() < give_up:
        lc.handle_timeout(20)


def decode(cls, data):
    try:
        return cls.decode(data)
    except (ValueError, struct.error):  # our own injected garbage comes back too
        return None


def watch(lc, seconds, plant, signer):
    """Records the plant's status and sensor times for `seconds` from its first status
    (a window from the watcher's own start ended before a kill at 0.8 s of the run in 2
    of 9 runs)."""
    status, sensors = [], []
    def on_status(_, data):
        s = plant["status_type"].decode(data)
        status.append({"t": time.monotonic(), "seq": s.seq, "mode": s.mode,
                       "tripped": bool(s.watchdog_tripped), "since": s.ticks_since_command})
    lc.subscribe(plant["status"], on_status)
    lc.subscribe(plant["sensors"], lambda _, d: sensors.append(time.monotonic()))
    ready()
    wait_for(lc, lambda: status)
    pump(lc, seconds)
    return {"status": status, "sensor_times": sensors}


def inject(lc, seconds, plant, signer):
    latest = {"seq": None}
    S, C = plant["sensors"], plant["command"]
    def on_sensors(_, data):
        m = decode(plant["sensors_type"], data)
        if m is not None:
            latest["seq"] = m.seq
    lc.subscribe(S, on_sensors)
    ready()
    rng = random.Random(5)
    sent = {"command": {"garbage": 0, "stale": 0, "out_of_order": 0},
            "sensors": {"garbage": 0, "stale": 0}}
    wait_for(lc, lambda: latest["seq"] is not None and latest["seq"] >= 10)
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        lc.handle_timeout(20)
        seq = latest["seq"]
        if seq is None or seq < 10:
            continue
        time.sleep(0.004)  # a few hundred bursts a second: hostile, not a flood that UDP drops
        # undecodable: random bytes, a truncated command, another type's fingerprint
        lc.publish(C, bytes(rng.randrange(256) for _ in range(rng.randrange(1, 80))))
        good = plant["command_type"]()
        good.seq, good.utime = seq - 3, 0
        lc.publish(C, signer.encode(good)[:-4])
        lc.publish(C, signer.encode(T.lcmt_controller_status()))
        sent["command"]["garbage"] += 3
        lc.publish(C, signer.encode(good))             # seq of a past tick
        sent["command"]["stale"] += 1
        future = plant["command_type"]()
        future.seq, future.utime = seq + 100000, 0
        lc.publish(C, signer.encode(future))           # a tick not published yet
        sent["command"]["out_of_order"] += 1
        # the controller's side
        lc.publish(S, b"\x00" * 7)
        old = plant["sensors_type"]()
        old.seq = seq - 5
        lc.publish(S, signer.encode(old)[:-1])
        lc.publish(S, signer.encode(plant["status_type"]()))
        sent["sensors"]["garbage"] += 3
        lc.publish(S, signer.encode(old))               # stale seq: never used
        sent["sensors"]["stale"] += 1
    return sent


def nan(lc, count, plant, signer):
    commands = {}
    def on_command(_, data):
        c = T.lcmt_ehb_command.decode(data)
        commands[c.seq] = {"torque": c.motor_torque_nm, "fault": bool(c.fault),
                           "p_des": c.pressure_desired_pa}
    lc.subscribe(plant["command"], on_command)
    heard = []
    lc.subscribe(CONTROLLER_STATUS, lambda _, d: heard.append(1))
    ready()
    end = time.monotonic() + 10
    while not heard and time.monotonic() < end:  # the controller's heartbeat
        lc.handle_timeout(50)
    bad_values = [float("nan"), float("inf"), -float("inf"), 1e12, -5e6]
    bad = {}
    for seq in range(count):
        m = T.lcmt_ehb_sensors()
        m.seq, m.utime = seq, seq * 1000
        m.request_source, m.pressure_request_pa = 0, 5e6
        m.master_pressure_pa, m.circuit_count = 2e6 * min(1.0, seq / 50), 2
        m.encoder_counts = 40 * seq
        if seq % 4 == 3:
            which = (seq // 4) % 3
            value = bad_values[(seq // 12) % len(bad_values)]
            if which == 0:
                m.master_pressure_pa = value
            elif which == 1:
                m.pedal_angle_rad = value
            else:
                m.pressure_request_pa = value
            bad[seq] = repr(value)
        lc.publish(plant["sensors"], signer.encode(m))
        lc.handle_timeout(20)
    pump(lc, 0.3)
    return {"commands": commands, "bad": bad}


def client(lc, seconds, plant, signer):
    got = {"sensors": 0, "max_pressure": 0.0}
    def on_sensors(_, data):
        s = T.lcmt_ehb_sensors.decode(data)
        got["sensors"] += 1
        got["max_pressure"] = max(got["max_pressure"], s.master_pressure_pa)
        c = T.lcmt_ehb_command()
        c.utime, c.seq = s.utime, s.seq
        # A crude pressure loop: load torque feed-forward plus a P term, clamped.
        error = s.pressure_request_pa - s.master_pressure_pa
        c.motor_torque_nm = max(-2.0, min(2.0, 1.4e-7 * s.pressure_request_pa + 4e-7 * error))
        c.pressure_desired_pa = s.pressure_request_pa
        lc.publish(plant["command"], signer.encode(c))
    lc.subscribe(plant["sensors"], on_sensors)
    ready()
    wait_for(lc, lambda: got["sensors"])
    pump(lc, seconds)
    return got


def hostile(lc, seconds, plant, signer, attack):
    """A stranger on the bus (no key: `signer` leaves the MAC zero or uses a wrong key):
      commands    forged commands echoing each sample's seq and utime, full torque /
                  valve open (what a real command would look like)
      heartbeats  forged controller heartbeats, 200 a second
      replay      verbatim copies of the real sensor and command messages (valid MACs)
      jumps       forged samples 1..999 ticks ahead of the stream (in the seq window)
      flood       all of the above and well-formed forged commands as fast as it can
    Stops (and reports what it sent) once the plant has been silent for 0.3 s."""
    S, C = plant["sensors"], plant["command"]
    # heartbeats_in_run: those sent within 5 ms of a sample (the plant is running and
    # reads them all)
    sent = {"commands": 0, "heartbeats": 0, "heartbeats_in_run": 0, "replayed": 0, "jumps": 0}
    rng = random.Random(11)
    queue = []
    last_sample = [None]
    seen = set()  # freshness values handled: the plant's samples, and what we sent
    def forged_command(m):
        c = plant["command_type"]()
        c.seq, c.utime = m.seq, m.utime
        if plant is PLANTS["ehb"]:
            c.motor_torque_nm, c.pressure_desired_pa = 3.0, 1e7
        else:
            c.valve_command = 1.0
        return c
    def on_sensors(_, data):
        m = decode(plant["sensors_type"], data)
        # each of the plant's samples once (our forgeries and copies come back too)
        if m is None or m.freshness_ns == 0 or m.freshness_ns in seen:
            return
        seen.add(m.freshness_ns)
        last_sample[0] = time.monotonic()
        if attack in ("commands", "flood"):
            forged = forged_command(m)
            lc.publish(C, signer.encode(forged))
            seen.add(forged.freshness_ns)
            sent["commands"] += 1
        if attack in ("replay", "flood"):
            queue.append((S, data))
        if attack in ("jumps", "flood"):
            j = plant["sensors_type"].decode(data)
            j.seq += rng.randrange(1, 1000)
            j.utime = j.seq * 1000
            lc.publish(S, signer.encode(j))
            seen.add(j.freshness_ns)
            sent["jumps"] += 1
    def on_command(_, data):
        c = decode(plant["command_type"], data)
        if c is None or c.freshness_ns in seen:
            return
        seen.add(c.freshness_ns)
        if attack in ("replay", "flood"):
            queue.append((C, data))
    lc.subscribe(S, on_sensors)
    lc.subscribe(C, on_command)
    ready()
    end = time.monotonic() + seconds
    next_beat = 0.0
    while time.monotonic() < end:
        lc.handle_timeout(1)
        now = time.monotonic()
        if last_sample[0] is not None and now - last_sample[0] > 0.3:
            break  # the run is over
        if attack in ("heartbeats", "flood") and now >= next_beat:
            beat = T.lcmt_controller_status()
            lc.publish(CONTROLLER_STATUS, signer.encode(beat))
            sent["heartbeats"] += 1
            sent["heartbeats_in_run"] += (last_sample[0] is not None and
                                          now - last_sample[0] < 0.005)
            next_beat = now + 0.005
        # a replay a few ms later: the original has been accepted by then
        while len(queue) > 3:
            channel, data = queue.pop(0)
            lc.publish(channel, data)
            sent["replayed"] += 1
        if attack == "flood":
            for _ in range(5):
                c = plant["command_type"]()
                c.seq, c.utime = rng.randrange(0, 20000), 0
                lc.publish(C, signer.encode(c))
                seen.add(c.freshness_ns)
                sent["commands"] += 1
    return sent


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lcm-url", required=True)
    ap.add_argument("what", choices=["watch", "inject", "nan", "client", "hostile"])
    ap.add_argument("amount", type=float)
    ap.add_argument("--plant", choices=sorted(PLANTS), default="ehb")
    ap.add_argument("--key-file", help="sign with the run's key (default: unsigned)")
    ap.add_argument("--wrong-key", action="store_true", help="sign with a random key")
    ap.add_argument("--attack", choices=["commands", "heartbeats", "replay", "jumps", "flood"])
    a = ap.parse_args()
    key = hil_auth.read_key(a.key_file) if a.key_file else None
    if a.wrong_key:
        key = os.urandom(hil_auth.KEY_BYTES)
    signer = hil_auth.Signer(key)
    plant = PLANTS[a.plant]
    lc = lcm.LCM(a.lcm_url)
    if a.what == "hostile":
        result = hostile(lc, a.amount, plant, signer, a.attack)
    else:
        fn = {"watch": watch, "inject": inject, "nan": nan, "client": client}[a.what]
        result = fn(lc, int(a.amount) if a.what == "nan" else a.amount, plant, signer)
    print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
