"""A third-party LCM participant for the bridge tests, run inside the test's network
namespace (`ip netns exec`). It uses only the PyPI `lcm` package and the Python types
lcm-gen generated at build time (PYTHONPATH=<build>/bridge/python).

  watch  SECONDS             record plant status and count sensor messages
                             (--sensors-channel: EHCTL_SENSORS by default)
  inject SECONDS             garbage, truncated, foreign-fingerprint, stale and
                             future messages on the command and sensor channels
  nan    COUNT               play the plant: samples with NaN/inf/out-of-range values
  client SECONDS             play the controller: answer each sample with a command

Prints 'ready' once subscribed, then one JSON document at the end."""
import argparse
import json
import math
import os
import random
import struct
import sys
import time

import lcm
from ehctl_lcm import (lcmt_ehctl_actuator_command, lcmt_ehctl_controller_status,
                       lcmt_ehctl_plant_status, lcmt_ehctl_sensors)

SENSORS, COMMAND = "EHCTL_SENSORS", "EHCTL_COMMAND"
PLANT_STATUS, CONTROLLER_STATUS = "EHCTL_PLANT_STATUS", "EHCTL_CONTROLLER_STATUS"


def ready():
    print("ready", flush=True)


def pump(lc, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        lc.handle_timeout(max(1, int((end - time.monotonic()) * 1000)))


def watch(lc, seconds, sensors_channel=SENSORS):
    status, sensors = [], []
    def on_status(_, data):
        s = lcmt_ehctl_plant_status.decode(data)
        status.append({"t": time.monotonic(), "seq": s.seq, "mode": s.mode,
                       "tripped": bool(s.watchdog_tripped), "since": s.ticks_since_command})
    lc.subscribe(PLANT_STATUS, on_status)
    lc.subscribe(sensors_channel, lambda _, d: sensors.append(time.monotonic()))
    ready()
    pump(lc, seconds)
    return {"status": status, "sensor_times": sensors}


def inject(lc, seconds):
    latest = {"seq": None}
    def on_sensors(_, data):
        try:  # our own injected garbage comes back too
            latest["seq"] = lcmt_ehctl_sensors.decode(data).seq
        except (ValueError, struct.error):
            pass
    lc.subscribe(SENSORS, on_sensors)
    ready()
    rng = random.Random(5)
    sent = {"command": {"garbage": 0, "stale": 0, "out_of_order": 0},
            "sensors": {"garbage": 0, "stale": 0}}
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        lc.handle_timeout(20)
        seq = latest["seq"]
        if seq is None or seq < 10:
            continue
        time.sleep(0.004)  # a few hundred bursts a second: hostile, not a flood that UDP drops
        # undecodable: random bytes, a truncated command, another type's fingerprint
        lc.publish(COMMAND, bytes(rng.randrange(256) for _ in range(rng.randrange(1, 80))))
        good = lcmt_ehctl_actuator_command()
        good.seq, good.utime, good.motor_torque_nm = seq - 3, 0, 3.0
        lc.publish(COMMAND, good.encode()[:-4])
        lc.publish(COMMAND, lcmt_ehctl_controller_status().encode())
        sent["command"]["garbage"] += 3
        lc.publish(COMMAND, good.encode())             # seq of a past tick
        sent["command"]["stale"] += 1
        future = lcmt_ehctl_actuator_command()
        future.seq, future.utime, future.motor_torque_nm = seq + 100000, 0, 3.0
        lc.publish(COMMAND, future.encode())           # a tick not published yet
        sent["command"]["out_of_order"] += 1
        # the controller's side
        lc.publish(SENSORS, b"\x00" * 7)
        old = lcmt_ehctl_sensors()
        old.seq, old.master_pressure_pa = seq - 5, float("nan")
        lc.publish(SENSORS, old.encode()[:-1])
        lc.publish(SENSORS, lcmt_ehctl_plant_status().encode())
        sent["sensors"]["garbage"] += 3
        lc.publish(SENSORS, old.encode())               # stale seq (and NaN: never used)
        sent["sensors"]["stale"] += 1
    return sent


def nan(lc, count):
    commands = {}
    def on_command(_, data):
        c = lcmt_ehctl_actuator_command.decode(data)
        commands[c.seq] = {"torque": c.motor_torque_nm, "fault": bool(c.fault),
                           "p_des": c.pressure_desired_pa}
    lc.subscribe(COMMAND, on_command)
    heard = []
    lc.subscribe(CONTROLLER_STATUS, lambda _, d: heard.append(1))
    ready()
    end = time.monotonic() + 10
    while not heard and time.monotonic() < end:  # the controller's heartbeat
        lc.handle_timeout(50)
    bad_values = [float("nan"), float("inf"), -float("inf"), 1e12, -5e6]
    bad = {}
    for seq in range(count):
        m = lcmt_ehctl_sensors()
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
        lc.publish(SENSORS, m.encode())
        lc.handle_timeout(20)
    pump(lc, 0.3)
    return {"commands": commands, "bad": bad}


def client(lc, seconds):
    got = {"sensors": 0, "max_pressure": 0.0}
    def on_sensors(_, data):
        s = lcmt_ehctl_sensors.decode(data)
        got["sensors"] += 1
        got["max_pressure"] = max(got["max_pressure"], s.master_pressure_pa)
        c = lcmt_ehctl_actuator_command()
        c.utime, c.seq = s.utime, s.seq
        # A crude pressure loop: load torque feed-forward plus a P term, clamped.
        error = s.pressure_request_pa - s.master_pressure_pa
        c.motor_torque_nm = max(-2.0, min(2.0, 1.4e-7 * s.pressure_request_pa + 4e-7 * error))
        c.pressure_desired_pa = s.pressure_request_pa
        lc.publish(COMMAND, c.encode())
    lc.subscribe(SENSORS, on_sensors)
    ready()
    pump(lc, seconds)
    return got


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lcm-url", required=True)
    ap.add_argument("what", choices=["watch", "inject", "nan", "client"])
    ap.add_argument("amount", type=float)
    ap.add_argument("--sensors-channel", default=SENSORS,
                    help="watch: the plant's sensor channel (EHCTL_EHS_SENSORS for the EHS)")
    a = ap.parse_args()
    lc = lcm.LCM(a.lcm_url)
    result = {"watch": lambda l, s: watch(l, s, a.sensors_channel), "inject": inject, "nan": lambda l, n: nan(l, int(n)),
              "client": client}[a.what](lc, a.amount)
    print(json.dumps(result), flush=True)


if __name__ == "__main__":
    main()
