#!/usr/bin/env python3
"""Read an LCM log of the HIL bridge (`ehctl hil --log OUT.lcmlog`, or lcm-logger run
by hand) with the PyPI `lcm` package and the Python types lcm-gen generated at build
time (<build>/bridge/python/ehctl_lcm), summarise it, plot it and replay it. The plant
is told by the channels the log holds: EHB (paper A: EHCTL_EHB_SENSORS /
EHCTL_EHB_COMMAND), EHS (paper B: EHCTL_EHS_SENSORS / EHCTL_EHS_COMMAND) or the DC-motor
servo (EHCTL_DCM_SENSORS / EHCTL_DCM_COMMAND); a log with none is an error.

  hil_log.py summary LOG [--json OUT.json]   plant, channels, ticks, answered samples, latency
  hil_log.py plot LOG --out OUT.png          EHB: pressures and p_des, motor torque, latency;
                                             EHS: force command vs load cell, valve command
                                             and friction estimate, p1/p2/supply, latency;
                                             DCM: angle reference vs encoder, voltage and
                                             friction estimate, current, latency
  hil_log.py replay LOG --key-file KEY --lcm-url URL [--speed S | --lockstep]
                                             publish the log's sensor samples again, each
                                             with a new freshness value and MAC; paced
                                             as recorded, or each waiting for its command

Replay: the nodes drop a copy of an old message (its freshness value is spent), so the
samples are re-stamped and signed again with the run's key. `ehctl hil --log OUT` keeps
that key beside the log in OUT.key (mode 0600); give the same file to the controller_node
that is to answer the replay (--key-file OUT.key).

Latency is the logger's view: receive time of the command echoing seq k minus that of
sensor sample k (lcm-logger timestamps, µs), next to the plant's own round trip
(`last_rtt_us` of the plant's status, every 10 ticks). The types are found through
PYTHONPATH, --types DIR, $EHCTL_BUILD_DIR/bridge/python or <repo>/build*/bridge/python.
"""
import argparse
import json
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import lcm

CONTROLLER_STATUS = "EHCTL_CONTROLLER_STATUS"
LOG_MAGIC = b"\xed\xa1\xda\x01"  # every event of an LCM log starts with this word


@dataclass(frozen=True)
class Trace:
    """One line of a plot panel: `value(sensor, command)` of each sample (the command is
    None for an unanswered one; a trace `of` "command" is drawn only where it exists)."""
    label: str
    value: object
    of: str = "sensor"  # "sensor" | "command"
    style: str = "-"
    lw: float = 0.8
    right: bool = False  # on the panel's second y axis


@dataclass(frozen=True)
class Panel:
    ylabel: str
    traces: tuple
    ylabel_right: str = None
    faults: bool = False  # mark samples answered with the safe command (at 0)


@dataclass(frozen=True)
class Plant:
    """What tells one plant's log apart and how to read and draw it."""
    name: str
    sensors: str  # channel
    command: str
    status: str
    sensors_type: str  # class in ehctl_lcm
    command_type: str
    status_type: str
    panels: object  # sensors_by_seq -> [Panel] (the latency panel comes last, for all)
    fault_label: str = "fault (safe command)"


MPA, KN = 1e-6, 1e-3  # Pa -> MPa, N -> kN


def _ehb_panels(sensors):
    n_wheels = max((m.circuit_count for _, m in sensors.values()), default=0)
    wheels = tuple(Trace(f"wheel {i + 1} (sensor)",
                         lambda s, c, i=i: s.wheel_pressure_pa[i] * MPA, lw=0.6)
                   for i in range(n_wheels))
    pressures = (Trace("master p_m (sensor)", lambda s, c: s.master_pressure_pa * MPA),
                 *wheels,
                 Trace("p_des (controller)", lambda s, c: c.pressure_desired_pa * MPA,
                       of="command", style="k--", lw=0.9))
    command = (Trace("motor torque", lambda s, c: c.motor_torque_nm, of="command"),
               Trace("friction compensation", lambda s, c: c.friction_estimate_nm, of="command"))
    return [Panel("pressure [MPa]", pressures),
            Panel("command [N·m]", command, faults=True)]


def _ehs_panels(sensors):
    force = (Trace("F_cmd (scenario)", lambda s, c: s.force_command_n * KN, style="k--"),
             Trace("load cell (sensor)", lambda s, c: s.load_cell_n * KN),
             Trace("(p1 − p2)·A fed back (controller)", lambda s, c: c.pressure_force_n * KN,
                   of="command"))
    valve = (Trace("valve command u", lambda s, c: c.valve_command, of="command"),
             Trace("friction estimate F̂ (right axis)", lambda s, c: c.friction_estimate_n,
                   of="command", style="C1-", right=True))
    pressures = (Trace("p1 (sensor)", lambda s, c: s.p1_pa * MPA),
                 Trace("p2 (sensor)", lambda s, c: s.p2_pa * MPA),
                 Trace("supply (sensor)", lambda s, c: s.supply_pressure_pa * MPA))
    return [Panel("force [kN]", force),
            Panel("valve command u [-1…1]", valve, ylabel_right="friction estimate F̂ [N]",
                  faults=True),
            Panel("pressure [MPa]", pressures)]


# The default encoder (sensors.encoder_counts_per_rev = 2000); the log does not say.
_DCM_RAD_PER_COUNT = 2 * math.pi / 2000


def _dcm_panels(sensors):
    angle = (Trace("θ* (scenario)", lambda s, c: s.position_reference_rad, style="k--"),
             Trace("encoder (sensor)", lambda s, c: s.encoder_counts * _DCM_RAD_PER_COUNT))
    voltage = (Trace("voltage u", lambda s, c: c.voltage_v, of="command"),
               Trace("friction estimate T̂_f (right axis)", lambda s, c: c.friction_estimate_nm,
                     of="command", style="C1-", right=True))
    current = (Trace("current (sensor)", lambda s, c: s.current_a),)
    return [Panel("angle [rad]", angle),
            Panel("voltage [V]", voltage, ylabel_right="friction estimate T̂_f [N·m]", faults=True),
            Panel("current [A]", current)]


PLANTS = (
    Plant("ehb", "EHCTL_EHB_SENSORS", "EHCTL_EHB_COMMAND", "EHCTL_EHB_PLANT_STATUS",
          "lcmt_ehb_sensors", "lcmt_ehb_command", "lcmt_ehb_plant_status", _ehb_panels),
    Plant("ehs", "EHCTL_EHS_SENSORS", "EHCTL_EHS_COMMAND", "EHCTL_EHS_PLANT_STATUS",
          "lcmt_ehs_sensors", "lcmt_ehs_command", "lcmt_ehs_plant_status", _ehs_panels,
          fault_label="fault (valve centred)"),
    Plant("dcm", "EHCTL_DCM_SENSORS", "EHCTL_DCM_COMMAND", "EHCTL_DCM_PLANT_STATUS",
          "lcmt_dcm_sensors", "lcmt_dcm_command", "lcmt_dcm_plant_status", _dcm_panels,
          fault_label="fault (0 V)"),
)


def _import_types(types_dir=None):
    candidates = []
    if types_dir:
        candidates.append(Path(types_dir))
    if os.environ.get("EHCTL_BUILD_DIR"):
        candidates.append(Path(os.environ["EHCTL_BUILD_DIR"]) / "bridge" / "python")
    repo = Path(__file__).resolve().parents[2]
    candidates += sorted(repo.glob("build*/bridge/python"))
    try:
        import ehctl_lcm  # noqa: F401  (already on PYTHONPATH)
    except ImportError:
        for c in candidates:
            if (c / "ehctl_lcm" / "__init__.py").exists():
                sys.path.insert(0, str(c))
                break
    import ehctl_lcm
    return ehctl_lcm


class HilLog:
    """The bridge's messages of one log, decoded. Messages that do not decode (hostile
    traffic, foreign types) are counted in `undecodable`, never raised. `plant` is the
    Plant whose sensor or command channel the log holds (None if neither or both:
    `plant_error` says which); `sensors` and `commands` are that plant's messages."""

    def __init__(self, path, types_dir=None):
        t = self.types = _import_types(types_dir)
        decoders = {CONTROLLER_STATUS: t.lcmt_controller_status}
        for p in PLANTS:
            decoders[p.sensors] = getattr(t, p.sensors_type)
            decoders[p.command] = getattr(t, p.command_type)
            decoders[p.status] = getattr(t, p.status_type)
        self.path = str(path)
        self.counts = {}
        self.undecodable = 0
        # channel -> [(logger timestamp [µs], message)], in log order
        self.by_channel = {ch: [] for ch in decoders}
        with open(self.path, "rb") as f:  # OSError for a missing file
            magic = f.read(4)
        if magic and magic != LOG_MAGIC:
            raise ValueError("not an LCM log (no event sync word at the start)")
        log = lcm.EventLog(self.path, "r")
        for event in log:
            self.counts[event.channel] = self.counts.get(event.channel, 0) + 1
            decoder = decoders.get(event.channel)
            if decoder is None:
                continue
            try:
                msg = decoder.decode(event.data)
            except Exception:  # garbage, truncated, another fingerprint
                self.undecodable += 1
                continue
            self.by_channel[event.channel].append((event.timestamp, msg))
        log.close()
        self.controller_status = self.by_channel[CONTROLLER_STATUS]
        present = [p for p in PLANTS if self.counts.get(p.sensors) or self.counts.get(p.command)]
        self.plant = present[0] if len(present) == 1 else None
        if not present:
            self.plant_error = "no sensor or command channel of a known plant (" + ", ".join(
                f"{p.name.upper()}: {p.sensors} / {p.command}" for p in PLANTS) + ")"
        elif len(present) > 1:
            self.plant_error = "holds the channels of more than one plant (" + ", ".join(
                p.name for p in present) + ")"
        else:
            self.plant_error = None
        self.plant_status = self.by_channel[self.plant.status] if self.plant else []
        self.sensors = self.by_channel[self.plant.sensors] if self.plant else []
        self.commands = self.by_channel[self.plant.command] if self.plant else []

    def sensors_by_seq(self):
        """First sensor message of each seq (a replayed log may repeat none)."""
        out = {}
        for ts, m in self.sensors:
            out.setdefault(m.seq, (ts, m))
        return out

    def commands_by_seq(self):
        """First command echoing each seq."""
        out = {}
        for ts, c in self.commands:
            out.setdefault(c.seq, (ts, c))
        return out

    def latency_us(self):
        """seq -> logger-seen latency sensor k -> command k [µs]."""
        s, c = self.sensors_by_seq(), self.commands_by_seq()
        return {k: c[k][0] - s[k][0] for k in s if k in c}

    def summary(self):
        s, c = self.sensors_by_seq(), self.commands_by_seq()
        lat = sorted(self.latency_us().values())
        rtt = sorted(m.last_rtt_us for _, m in self.plant_status if m.last_rtt_us > 0)
        return {
            "log": self.path,
            "plant": self.plant.name if self.plant else None,
            "channels": self.counts,
            "undecodable": self.undecodable,
            "sensor_samples": len(s),
            "seq_range": [min(s), max(s)] if s else None,
            "commands": len(c),
            "answered": sum(1 for k in s if k in c),
            "unanswered": sorted(k for k in s if k not in c)[:20],
            "logger_latency_us": _percentiles(lat),
            "plant_rtt_us": _percentiles(rtt),
            "final_mode": self.plant_status[-1][1].mode if self.plant_status else None,
            "watchdog_trips": self.plant_status[-1][1].watchdog_trips if self.plant_status else None,
        }

    def plot(self, out_png, title=None):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        s, c = self.sensors_by_seq(), self.commands_by_seq()
        seqs = sorted(s)
        answered = [k for k in seqs if k in c]
        panels = self.plant.panels(s)
        fig, axes = plt.subplots(len(panels) + 1, 1, figsize=(10, 3 * len(panels) + 3),
                                 sharex=True)
        for ax, panel in zip(axes, panels):
            right = ax.twinx() if panel.ylabel_right else None
            for tr in panel.traces:
                ks = answered if tr.of == "command" else seqs
                (right if tr.right else ax).plot(
                    [s[k][1].utime * 1e-6 for k in ks],
                    [tr.value(s[k][1], c[k][1] if k in c else None) for k in ks],
                    tr.style, lw=tr.lw, label=tr.label)
            faults = [k for k in answered if c[k][1].fault] if panel.faults else []
            if faults:
                ax.plot([s[k][1].utime * 1e-6 for k in faults], [0.0] * len(faults), "rx",
                        label=self.plant.fault_label)
            ax.set_ylabel(panel.ylabel)
            handles, labels = ax.get_legend_handles_labels()
            if right is not None:
                right.set_ylabel(panel.ylabel_right)
                more = right.get_legend_handles_labels()
                handles, labels = handles + more[0], labels + more[1]
            ax.legend(handles, labels, loc="best", fontsize=8)
        ax = axes[-1]
        lat = self.latency_us()
        lk = sorted(lat)
        ax.plot([s[k][1].utime * 1e-6 for k in lk], [lat[k] for k in lk], ".", ms=1.5,
                label="sensor → command (logger)")
        ps = [(m.utime * 1e-6, m.last_rtt_us) for _, m in self.plant_status if m.last_rtt_us > 0]
        if ps:
            ax.plot(*zip(*ps), ".", ms=2, label="plant round trip (status)")
        ax.set_yscale("log")
        ax.set_ylabel("latency [µs]")
        ax.set_xlabel("plant time [s]")
        ax.legend(loc="best", fontsize=8)
        summ = self.summary()
        fig.suptitle(title or f"{Path(self.path).name} ({self.plant.name.upper()}): "
                              f"{summ['sensor_samples']} samples, {summ['answered']} answered")
        fig.tight_layout()
        fig.savefig(out_png, dpi=110)
        plt.close(fig)


def replay(log, key_file, url, speed=1.0, lockstep=False, resend_s=0.05, give_up_s=2.0):
    """Publish the log's sensor samples on `url` again, in order, each seq once, each
    re-stamped and signed with the key in `key_file`. Timed (default): spaced as they
    were recorded, divided by `speed`. `lockstep`: each sample waits for the command
    echoing its seq, sent again (a new freshness value) every `resend_s` until it comes,
    as the plant's lockstep mode does: a datagram lost on the way costs a resend, so the
    controller sees every sample the log holds. Returns {"sent", "answered", "resent"}."""
    import time
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import hil_auth
    signer = hil_auth.Signer(hil_auth.read_key(key_file))
    lc = lcm.LCM(url)
    answered = set()
    if lockstep:
        command_type = getattr(log.types, log.plant.command_type)

        def on_command(_channel, data):
            try:
                answered.add(command_type.decode(data).seq)
            except Exception:  # not ours: ignored
                pass
        lc.subscribe(log.plant.command, on_command)
    start_wall, start_log, sent, resent, seen = time.monotonic(), None, 0, 0, set()
    for ts, m in log.sensors:
        if m.seq in seen:  # a sample the plant sent twice (its command was late)
            continue
        seen.add(m.seq)
        if not lockstep:
            start_log = ts if start_log is None else start_log
            wait = start_wall + (ts - start_log) * 1e-6 / speed - time.monotonic()
            if wait > 0:
                time.sleep(wait)
        lc.publish(log.plant.sensors, signer.encode(m))
        sent += 1
        if not lockstep:
            continue
        give_up = time.monotonic() + give_up_s
        resend_at = time.monotonic() + resend_s
        while m.seq not in answered:
            now = time.monotonic()
            if now >= give_up:
                raise RuntimeError(f"no command for sample seq {m.seq} within {give_up_s} s")
            if now >= resend_at:
                lc.publish(log.plant.sensors, signer.encode(m))
                resent += 1
                resend_at = now + resend_s
            lc.handle_timeout(max(1, int((min(resend_at, give_up) - now) * 1000)))
    return {"sent": sent, "answered": len(answered & seen) if lockstep else None,
            "resent": resent}


def _percentiles(values):
    if not values:
        return None
    v = sorted(values)
    def p(q):
        return v[min(len(v) - 1, max(0, math.ceil(q / 100 * len(v)) - 1))]
    return {"p50": p(50), "p99": p(99), "p999": p(99.9), "max": v[-1], "count": len(v)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--types", help="directory holding the generated ehctl_lcm package")
    sub = ap.add_subparsers(dest="what", required=True)
    a_sum = sub.add_parser("summary", help="print a JSON summary of the log")
    a_sum.add_argument("log")
    a_sum.add_argument("--json", help="also write it here")
    a_plot = sub.add_parser("plot", help="the plant's signals, command and latency to PNG")
    a_plot.add_argument("log")
    a_plot.add_argument("--out", required=True)
    a_plot.add_argument("--title")
    a_rep = sub.add_parser("replay", help="publish the sensor samples again, re-signed")
    a_rep.add_argument("log")
    a_rep.add_argument("--key-file", required=True, help="the run's key (OUT.key of --log OUT)")
    a_rep.add_argument("--lcm-url", required=True)
    a_rep.add_argument("--speed", type=float, default=1.0, help="pace relative to the recording")
    a_rep.add_argument("--lockstep", action="store_true",
                       help="wait for each sample's command (resending it) instead of pacing")
    a = ap.parse_args(argv)
    try:
        log = HilLog(a.log, a.types)
    except (OSError, ValueError) as e:
        print(f"error: {a.log}: {e}", file=sys.stderr)
        return 2
    if log.plant is None:
        print(f"error: {a.log}: {log.plant_error}", file=sys.stderr)
        return 2
    if a.what == "replay":
        try:
            print(json.dumps(replay(log, a.key_file, a.lcm_url, a.speed, a.lockstep)))
        except (OSError, ValueError) as e:
            print(f"error: {a.key_file}: {e}", file=sys.stderr)
            return 2
        except RuntimeError as e:
            print(f"error: replay: {e}", file=sys.stderr)
            return 1
        return 0
    if a.what == "summary":
        text = json.dumps(log.summary(), indent=2)
        print(text)
        if a.json:
            Path(a.json).write_text(text + "\n", encoding="utf-8")
    else:
        if not log.sensors:
            print(f"error: {a.log}: no {log.plant.sensors} messages", file=sys.stderr)
            return 2
        log.plot(a.out, a.title)
        print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
