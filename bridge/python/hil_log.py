#!/usr/bin/env python3
"""Read an LCM log of the HIL bridge (`ehctl hil --log OUT.lcmlog`, or lcm-logger run
by hand) with the PyPI `lcm` package and the Python types lcm-gen generated at build
time (<build>/bridge/python/ehctl_lcm), summarise it and plot it.

  hil_log.py summary LOG [--json OUT.json]   channels, ticks, answered samples, latency
  hil_log.py plot LOG --out OUT.png          pressures, motor command, latency

Latency is the logger's view: receive time of the command echoing seq k minus that of
sensor sample k (lcm-logger timestamps, µs), next to the plant's own round trip
(`last_rtt_us` of EHCTL_PLANT_STATUS, every 10 ticks). The types are found through
PYTHONPATH, --types DIR, $EHCTL_BUILD_DIR/bridge/python or <repo>/build*/bridge/python.
"""
import argparse
import json
import math
import os
import sys
from pathlib import Path

import lcm

SENSORS, COMMAND = "EHCTL_SENSORS", "EHCTL_COMMAND"
PLANT_STATUS, CONTROLLER_STATUS = "EHCTL_PLANT_STATUS", "EHCTL_CONTROLLER_STATUS"
LOG_MAGIC = b"\xed\xa1\xda\x01"  # every event of an LCM log starts with this word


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
    traffic, foreign types) are counted in `undecodable`, never raised."""

    def __init__(self, path, types_dir=None):
        t = _import_types(types_dir)
        decoders = {SENSORS: t.lcmt_ehctl_sensors, COMMAND: t.lcmt_ehctl_actuator_command,
                    PLANT_STATUS: t.lcmt_ehctl_plant_status,
                    CONTROLLER_STATUS: t.lcmt_ehctl_controller_status}
        self.path = str(path)
        self.counts = {}
        self.undecodable = 0
        # (logger timestamp [µs], message), in log order
        self.sensors, self.commands, self.plant_status, self.controller_status = [], [], [], []
        lists = {SENSORS: self.sensors, COMMAND: self.commands,
                 PLANT_STATUS: self.plant_status, CONTROLLER_STATUS: self.controller_status}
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
            lists[event.channel].append((event.timestamp, msg))
        log.close()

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
        t = [s[k][1].utime * 1e-6 for k in seqs]
        fig, ax = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
        ax[0].plot(t, [s[k][1].master_pressure_pa * 1e-6 for k in seqs], lw=0.8,
                   label="master p_m (sensor)")
        n_wheels = max((s[k][1].circuit_count for k in seqs), default=0)
        for i in range(n_wheels):
            ax[0].plot(t, [s[k][1].wheel_pressure_pa[i] * 1e-6 for k in seqs], lw=0.6,
                       label=f"wheel {i + 1} (sensor)")
        cs = [k for k in seqs if k in c]
        tc = [s[k][1].utime * 1e-6 for k in cs]
        ax[0].plot(tc, [c[k][1].pressure_desired_pa * 1e-6 for k in cs], "k--", lw=0.9,
                   label="p_des (controller)")
        ax[0].set_ylabel("pressure [MPa]")
        ax[0].legend(loc="best", fontsize=8)
        ax[1].plot(tc, [c[k][1].motor_torque_nm for k in cs], lw=0.8, label="motor torque")
        ax[1].plot(tc, [c[k][1].friction_estimate_nm for k in cs], lw=0.8,
                   label="friction compensation")
        faults = [k for k in cs if c[k][1].fault]
        if faults:
            ax[1].plot([s[k][1].utime * 1e-6 for k in faults], [0.0] * len(faults), "rx",
                       label="fault (safe command)")
        ax[1].set_ylabel("command [N·m]")
        ax[1].legend(loc="best", fontsize=8)
        lat = self.latency_us()
        lk = sorted(lat)
        ax[2].plot([s[k][1].utime * 1e-6 for k in lk], [lat[k] for k in lk], ".", ms=1.5,
                   label="sensor → command (logger)")
        ps = [(m.utime * 1e-6, m.last_rtt_us) for _, m in self.plant_status if m.last_rtt_us > 0]
        if ps:
            ax[2].plot(*zip(*ps), ".", ms=2, label="plant round trip (status)")
        ax[2].set_yscale("log")
        ax[2].set_ylabel("latency [µs]")
        ax[2].set_xlabel("plant time [s]")
        ax[2].legend(loc="best", fontsize=8)
        summ = self.summary()
        fig.suptitle(title or f"{Path(self.path).name}: {summ['sensor_samples']} samples, "
                              f"{summ['answered']} answered")
        fig.tight_layout()
        fig.savefig(out_png, dpi=110)
        plt.close(fig)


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
    a_plot = sub.add_parser("plot", help="pressures, command and latency to PNG")
    a_plot.add_argument("log")
    a_plot.add_argument("--out", required=True)
    a_plot.add_argument("--title")
    a = ap.parse_args(argv)
    try:
        log = HilLog(a.log, a.types)
    except (OSError, ValueError) as e:
        print(f"error: {a.log}: {e}", file=sys.stderr)
        return 2
    if a.what == "summary":
        text = json.dumps(log.summary(), indent=2)
        print(text)
        if a.json:
            Path(a.json).write_text(text + "\n", encoding="utf-8")
    else:
        if not log.sensors:
            print(f"error: {a.log}: no {SENSORS} messages", file=sys.stderr)
            return 2
        log.plot(a.out, a.title)
        print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
