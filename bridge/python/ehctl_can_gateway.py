#!/usr/bin/env python3
"""ehctl-can-gateway: bridge the EHB controller node's raw CAN frames on LCM to a CAN
bus that python-can can open.

  EHCTL_CAN_TX (lcmt_ehb_can_frame, ECU -> vehicle)  -->  bus.send()
  bus.recv()   (vehicle -> ECU)                      -->  EHCTL_CAN_RX

The bus is any python-can interface:
  --bus udp_multicast:239.74.163.2   (default; needs no kernel CAN: UDP multicast,
                                      keep it on loopback, e.g. in a network namespace)
  --bus socketcan:vcan0 | socketcan:can0   (a Linux CAN device, set up with `ip link`)
  --config FILE                      (a python-can configuration file naming interface,
                                      channel, bitrate, ...)
The gateway checks nothing: E2E and signal checks are the ECU's. It forwards classic
CAN data frames only (error, remote and CAN FD frames are counted and dropped). On
udp_multicast, where a sender hears its own frames, it drops the echoes of what it sent.

--netns NAME: open the bus here, then join the network namespace NAME for LCM (so
a can0 of this namespace serves nodes whose LCM stays on the loopback of NAME, as
`ehctl hil --can socketcan:can0` runs them).

Stops on SIGINT/SIGTERM or after --duration; prints one JSON line of counts at the
end (and writes it to --summary), with how far behind the bus it forwarded frames to
LCM: max_forward_lag_ms, and late_forwards, [receive stamp s, lag ms] of each frame
forwarded more than 10 ms after the kernel received it (a loaded host, a flood).
"""
import argparse
import collections
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path

CAN_RX, CAN_TX = "EHCTL_CAN_RX", "EHCTL_CAN_TX"
DEFAULT_BUS = "udp_multicast:239.74.163.2"
DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"
# A frame forwarded more than this behind its receive stamp is listed in the summary
# (a fifth of the ECU's 50 ms request timeout), at most MAX_LATE_RECORDS of them.
LATE_S, MAX_LATE_RECORDS = 0.010, 4096


def _import_lcm_types():
    """ehctl_lcm is generated at build time into <build>/bridge/python."""
    here = Path(__file__).resolve().parent
    candidates = [here]
    if os.environ.get("EHCTL_BUILD_DIR"):
        candidates.append(Path(os.environ["EHCTL_BUILD_DIR"]) / "bridge" / "python")
    candidates.append(here.parents[1] / "build" / "bridge" / "python")
    for c in candidates:
        if (c / "ehctl_lcm").is_dir() and str(c) not in sys.path:
            sys.path.insert(0, str(c))
            break
    from ehctl_lcm import lcmt_ehb_can_frame
    return lcmt_ehb_can_frame


def parse_bus(spec):
    """'INTERFACE:CHANNEL' -> (interface, channel); the channel may hold colons."""
    interface, sep, channel = spec.partition(":")
    if not sep or not interface or not channel:
        raise ValueError(f"--bus {spec!r}: expected INTERFACE:CHANNEL, e.g. {DEFAULT_BUS} or "
                         "socketcan:can0")
    return interface, channel


def join_netns(name):
    """setns(2) this thread into /run/netns/NAME (sockets opened before stay where they
    were). Python 3.11 has no os.setns: through libc."""
    import ctypes
    libc = ctypes.CDLL("libc.so.6", use_errno=True)
    fd = os.open(f"/run/netns/{name}", os.O_RDONLY)
    try:
        if libc.setns(fd, 0x40000000) != 0:  # CLONE_NEWNET
            raise OSError(ctypes.get_errno(), f"setns {name}")
    finally:
        os.close(fd)


def open_bus(args):
    import can
    if args.config:
        config = can.util.load_config(path=args.config)
        if "interface" not in config:
            raise ValueError(f"{args.config}: names no interface")
        return can.Bus(**config), config["interface"]
    interface, channel = parse_bus(args.bus)
    kw = {}
    if interface == "udp_multicast":
        kw = {"hop_limit": 0, "fd": False}  # TTL 0: never beyond this host
    if args.bitrate:
        kw["bitrate"] = args.bitrate
    bus = can.Bus(interface=interface, channel=channel, **kw)
    if interface == "udp_multicast":
        enlarge_receive_buffer(bus)
    return bus, interface


def enlarge_receive_buffer(bus, size=4 << 20):
    """A 4 MiB socket buffer so that a burst (a frame flood) waits instead of being
    dropped while this process is descheduled. Best effort: python-can keeps the socket
    in a private attribute."""
    import socket
    sock = getattr(getattr(bus, "_multicast", None), "_socket", None)
    if sock is None:
        return
    for opt in (getattr(socket, "SO_RCVBUFFORCE", None), socket.SO_RCVBUF):
        if opt is None:
            continue
        try:
            sock.setsockopt(socket.SOL_SOCKET, opt, size)
            return
        except OSError:
            pass


class Gateway:
    def __init__(self, lc, bus, frame_type, drop_echoes, wall_clock_stamps):
        self.lc, self.bus, self.frame_type = lc, bus, frame_type
        self.drop_echoes = drop_echoes
        self.wall_clock_stamps = wall_clock_stamps
        self.sent = collections.deque(maxlen=256)  # (id, data) awaiting their echo
        self.lock = threading.Lock()
        self.counts = collections.Counter()
        self.rx_seq = 0
        self.stop = threading.Event()
        # How far behind the bus this process forwards: now minus the frame's receive
        # stamp, where that is the kernel's on the wall clock (python-can's
        # udp_multicast and socketcan); other interfaces may stamp on their own clocks.
        self.max_lag_s = 0.0
        self.late = []  # [receive stamp s, lag ms] of frames forwarded > LATE_S behind

    def to_bus(self, _channel, data):
        import can
        try:
            f = self.frame_type.decode(data)
        except ValueError:
            self.counts["lcm_garbage"] += 1
            return
        if not 0 <= f.dlc <= 8:
            self.counts["lcm_garbage"] += 1
            return
        payload = bytes(f.data[:f.dlc])
        msg = can.Message(arbitration_id=f.arbitration_id, is_extended_id=f.is_extended_id,
                          dlc=f.dlc, data=payload)
        if self.drop_echoes:
            with self.lock:
                self.sent.append((f.arbitration_id, payload))
        try:
            self.bus.send(msg, timeout=0.01)
            self.counts["to_bus"] += 1
        except can.CanError as e:
            self.counts["bus_send_errors"] += 1
            if self.counts["bus_send_errors"] == 1:
                print(f"[can-gateway] send failed: {e}", file=sys.stderr)

    def is_echo(self, msg):
        if not self.drop_echoes:
            return False
        key = (msg.arbitration_id, bytes(msg.data))
        with self.lock:
            if self.sent and self.sent[0] == key:
                self.sent.popleft()
                return True
            if key in self.sent:  # an echo overtook nothing but was preceded by a lost one
                while self.sent and self.sent.popleft() != key:
                    pass
                return True
        return False

    def from_bus(self):
        while not self.stop.is_set():
            msg = self.bus.recv(timeout=0.1)
            if msg is None:
                continue
            if self.is_echo(msg):
                self.counts["echoes_dropped"] += 1
                continue
            if msg.is_error_frame or msg.is_remote_frame or msg.is_fd or msg.dlc > 8:
                self.counts["dropped_not_classic_data"] += 1
                continue
            now = time.time()
            if self.wall_clock_stamps:
                lag = now - msg.timestamp
                self.max_lag_s = max(self.max_lag_s, lag)
                if lag > LATE_S and len(self.late) < MAX_LATE_RECORDS:
                    self.late.append([round(msg.timestamp, 6), round(lag * 1e3, 3)])
            f = self.frame_type()
            f.utime = int(now * 1e6)
            f.seq = self.rx_seq
            self.rx_seq += 1
            f.arbitration_id = msg.arbitration_id
            f.is_extended_id = bool(msg.is_extended_id)
            f.dlc = msg.dlc
            data = bytes(msg.data[:msg.dlc])
            f.data = data + bytes(8 - len(data))
            self.lc.publish(CAN_RX, f.encode())
            self.counts["to_lcm"] += 1


def main(argv=None):
    ap = argparse.ArgumentParser(prog="ehctl-can-gateway", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lcm-url", default=DEFAULT_LCM_URL)
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--bus", default=DEFAULT_BUS, help=f"INTERFACE:CHANNEL (default {DEFAULT_BUS})")
    src.add_argument("--config", help="python-can configuration file")
    ap.add_argument("--bitrate", type=int, help="bit rate for interfaces that take one [bit/s]")
    ap.add_argument("--duration", type=float, default=0, help="stop after SECONDS (0: on a signal)")
    ap.add_argument("--summary", help="write the counts as JSON here")
    ap.add_argument("--netns", help="after opening the bus, use LCM in this network namespace")
    args = ap.parse_args(argv)

    try:
        frame_type = _import_lcm_types()
    except ImportError as e:
        print(f"ehctl-can-gateway: the LCM types are not built ({e}); build the bridge and set "
              "EHCTL_BUILD_DIR", file=sys.stderr)
        return 2
    import lcm
    try:
        bus, interface = open_bus(args)
    except (ValueError, OSError, ImportError) as e:
        print(f"ehctl-can-gateway: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # python-can raises its own types for a bus it cannot open
        print(f"ehctl-can-gateway: cannot open the bus: {e}", file=sys.stderr)
        return 2
    if args.netns:
        try:
            join_netns(args.netns)
        except OSError as e:
            print(f"ehctl-can-gateway: --netns {args.netns}: {e}", file=sys.stderr)
            return 2
    lc = lcm.LCM(args.lcm_url)
    gw = Gateway(lc, bus, frame_type, drop_echoes=interface == "udp_multicast",
                 wall_clock_stamps=interface in ("udp_multicast", "socketcan"))
    lc.subscribe(CAN_TX, gw.to_bus)
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, lambda *_: gw.stop.set())
    rx = threading.Thread(target=gw.from_bus, daemon=True)
    rx.start()
    print("ready", flush=True)
    end = time.monotonic() + args.duration if args.duration > 0 else None
    try:
        while not gw.stop.is_set() and (end is None or time.monotonic() < end):
            try:
                lc.handle_timeout(50)
            except OSError:  # interrupted by the stop signal
                if not gw.stop.is_set():
                    raise
    finally:
        gw.stop.set()
        rx.join(timeout=1)
        bus.shutdown()
    summary = dict(gw.counts)
    summary["max_forward_lag_ms"] = round(gw.max_lag_s * 1e3, 3)
    summary["late_forwards"] = gw.late
    line = json.dumps(summary, sort_keys=True)
    print(line, flush=True)
    if args.summary:
        Path(args.summary).write_text(line + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
