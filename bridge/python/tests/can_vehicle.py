"""The "vehicle" of the CAN tests: python-can + cantools on the bus, run inside the
test's network namespace. It encodes BrakeRequest with cantools from bridge/can/ehb.dbc
and protects it with its own CRC-8 (an implementation independent of the C++ one:
GF(2) long division by x^8+x^4+x^3+x^2+1), and records every EhbStatus it hears.

  aeb CSV        wait for the ECU's first status frame, send `idle` s of release
                 frames, then the request profile of `ehctl sim ehb-can-aeb --csv`
                 (column p_des_mpa, sampled every 10 ms), then `tail` s of release
  bad KIND       phases A (good 5 MPa), B (good mixed with KIND), C (KIND alone: the
                 requester is no longer usable), D (good again); see PHASES
Prints one JSON document at the end."""
import argparse
import csv
import json
import random
import sys
import threading
import time
from pathlib import Path

import can
import cantools

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from ehctl_can_gateway import enlarge_receive_buffer  # noqa: E402

DBC = Path(__file__).resolve().parents[2] / "can" / "ehb.dbc"
DB = cantools.database.load_file(DBC)
REQ = DB.get_message_by_name("BrakeRequest")
STATUS = DB.get_message_by_name("EhbStatus")
DATA_ID = {REQ.frame_id: 0x0101, STATUS.frame_id: 0x0201}
PERIOD = 0.010
PHASES = {"A": 0.4, "B": 0.3, "C": 0.5, "D": 0.3}  # [s]


def crc8_gsm_a(data):
    """Preset 0, no final XOR (what AUTOSAR E2E profile 1 computes), by long division."""
    n = int.from_bytes(bytes(data), "big") << 8
    while n.bit_length() >= 9:
        n ^= 0x11D << (n.bit_length() - 9)
    return n


def e2e_crc(frame_id, payload):
    did = DATA_ID[frame_id]
    return crc8_gsm_a(bytes([did & 0xFF, did >> 8]) + bytes(payload[1:]))


def request_frame(counter, pressure_mpa, kind=1, requester=2, crc_ok=True, raw_pressure=None):
    data = bytearray(REQ.encode({"BrkReq_CRC": 0, "BrkReq_AliveCounter": counter,
                                 "BrkReq_Type": kind, "BrkReq_Requester": requester,
                                 "BrkReq_TargetPressure": pressure_mpa,
                                 "BrkReq_TargetDecel": 0}, strict=False))
    if raw_pressure is not None:
        data[2:4] = raw_pressure.to_bytes(2, "little")
    data[0] = e2e_crc(REQ.frame_id, data) ^ (0 if crc_ok else 0x5A)
    return bytes(data)


class Vehicle:
    def __init__(self, channel):
        self.channel = channel
        self.bus = can.Bus(interface="udp_multicast", channel=channel, hop_limit=0, fd=False)
        enlarge_receive_buffer(self.bus, 32 << 20)  # the jammer's flood reaches it too
        self.status = []
        self.sent = []
        self.counter = 0
        self.junk = 0
        self.undecodable = 0
        self.stop, self.stop_time = threading.Event(), None
        self.rx = threading.Thread(target=self._receive, daemon=True)
        self.rx.start()

    def _receive(self):
        # Times are the kernel's receive stamps (python-can's udp_multicast reads them
        # with SO_TIMESTAMPNS, on the wall clock), so a backlog in this thread under the
        # flood does not delay them; after stop, the socket is drained first.
        while True:
            m = self.bus.recv(0.05)
            if self.stop.is_set() and (m is None or m.timestamp >= self.stop_time):
                return  # nothing older than the stop left in the socket
            if m is None:
                continue
            if m.arbitration_id != STATUS.frame_id:
                continue
            d = bytes(m.data)
            try:
                s = STATUS.decode(d, decode_choices=False)
            except Exception:  # not an EhbStatus the ECU sent; a test then fails on it
                self.undecodable += 1
                continue
            s["t"] = m.timestamp
            s["crc_ok"] = len(d) == 8 and e2e_crc(STATUS.frame_id, d) == d[0]
            self.status.append(s)

    def send(self, data, frame_id=None, dlc=None, what="good"):
        data = bytes(data)
        dlc = len(data) if dlc is None else dlc
        self.bus.send(can.Message(arbitration_id=frame_id or REQ.frame_id, is_extended_id=False,
                                  dlc=dlc, data=data[:dlc]))
        if what != "junk":
            self.sent.append({"t": time.time(), "what": what})

    def good(self, pressure_mpa, kind=1):
        self.send(request_frame(self.counter, pressure_mpa, kind))
        self.counter = (self.counter + 1) % 15

    def wait_for_ecu(self, timeout=10.0):
        end = time.time() + timeout
        while not self.status and time.time() < end:
            time.sleep(0.005)
        if not self.status:
            raise SystemExit("no EhbStatus from the ECU")

    def close(self):
        time.sleep(0.3)  # status frames still on their way
        self.stop_time = time.time()
        self.stop.set()
        self.rx.join(20)  # under the flood the backlog takes a while to drain
        self.bus.shutdown()


def every_period(duration, step, also_while=None):
    """Call step(k) at k * PERIOD for `duration` s (absolute schedule), and after that
    for as long as also_while() is true."""
    t0 = time.time()
    k = 0
    while k * PERIOD < duration - 1e-9 or (also_while is not None and also_while()):
        target = t0 + k * PERIOD
        while time.time() < target:
            time.sleep(min(0.0005, max(0.0, target - time.time())))
        step(k)
        k += 1


def run_aeb(v, csv_path, idle, tail):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    t_sim = [float(r["t_s"]) for r in rows]
    p_req = [float(r["p_des_mpa"]) for r in rows]
    profile = [p_req[min(range(len(t_sim)), key=lambda i: abs(t_sim[i] - k * PERIOD))]
               for k in range(int(round(t_sim[-1] / PERIOD)) + 1)]
    v.wait_for_ecu()
    every_period(idle, lambda k: v.good(0.0, kind=0))
    t_start = time.time()
    every_period(len(profile) * PERIOD, lambda k: v.good(profile[k]))
    every_period(tail, lambda k: v.good(0.0, kind=0))
    return {"t_start": t_start, "profile_mpa": profile, "period_s": PERIOD}


def bad_frame(v, kind, k, alone):
    """One unit of bad traffic of `kind` in slot k; `alone`: nothing good is sent."""
    c = v.counter
    if kind == "crc":
        v.send(request_frame(c, 5.0, crc_ok=False), what="bad")
        if alone:
            v.counter = (c + 1) % 15
    elif kind == "repeat":
        # B: every good frame is sent twice; C: one frame stuck on the same counter
        v.send(request_frame((c - 1) % 15, 5.0), what="bad")
    elif kind == "skip":
        v.counter = (c + 4) % 15  # three frames "lost" each time: beyond max delta 2
        v.send(request_frame(v.counter, 5.0), what="bad")
        v.counter = (v.counter + 1) % 15
    elif kind == "dlc":
        v.send(request_frame(c, 5.0), dlc=5 if k % 2 else 7, what="bad")
        if alone:
            v.counter = (c + 1) % 15
    elif kind == "unknown":
        v.send(bytes(random.getrandbits(8) for _ in range(8)),
               frame_id=random.choice([0x100, 0x102, 0x1FF, 0x7FF, 0x201 ^ 0x400]), what="bad")
    elif kind == "range":
        v.send(request_frame(c, 0.0, raw_pressure=30000), what="bad")  # 30 MPa > 20 MPa
        v.counter = (c + 1) % 15
    elif kind == "type3":
        v.send(request_frame(c, 5.0, kind=3), what="bad")
        v.counter = (c + 1) % 15
    elif kind == "silent":
        pass
    else:
        raise SystemExit(f"unknown kind {kind}")


def jam(channel, duration, rate_hz, sent, ready, go, done):
    """Another node on the bus (its own process) sending junk at rate_hz once `go` is
    set: random IDs, half of them BrakeRequest's, random DLC and bytes (made first).
    Sets `done` when it has sent its last frame (its process takes a while to end)."""
    import os
    if os.sched_getscheduler(0) == os.SCHED_FIFO:
        # below the vehicle, gateway and nodes (which preempt it), above the host's load
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(30))
    rng = random.Random(14)
    bus = can.Bus(interface="udp_multicast", channel=channel, hop_limit=0, fd=False)
    junk = []
    for _ in range(int(duration * rate_hz) + 1):
        dlc = rng.randint(0, 8)
        # any identifier but EhbStatus's: the junk impersonates no ECU
        frame_id = rng.choice([REQ.frame_id, rng.choice([i for i in range(0x800) if i != 0x201])])
        junk.append(can.Message(arbitration_id=frame_id,
                                is_extended_id=False, dlc=dlc,
                                data=bytes(rng.getrandbits(8) for _ in range(dlc))))
    ready.set()
    go.wait(60)
    t0 = time.time()
    n = 0
    while n < len(junk):
        now = time.time()
        if now - t0 >= duration:
            break
        due = min(len(junk), int((now - t0) * rate_hz) + 1)
        while n < due:
            bus.send(junk[n])
            n += 1
        time.sleep(0.0002)
    sent.value = n
    done.set()
    bus.shutdown()


class Jammer:
    def __init__(self, channel, duration, rate_hz):
        import multiprocessing
        self.duration = duration
        self.sent = multiprocessing.Value("l", 0)
        ready, self.go = multiprocessing.Event(), multiprocessing.Event()
        self.done = multiprocessing.Event()
        self.p = multiprocessing.Process(target=jam, args=(channel, duration, rate_hz,
                                                            self.sent, ready, self.go, self.done))
        self.p.start()
        ready.wait(30)

    def run(self, v, good_every_period):
        """Jam for the duration, with a good frame every 10 ms from `v` if asked, until
        the jammer has sent its last frame. Returns the achieved rate [Hz]. Its process
        is joined later (join()): good frames must not pause while it ends (a pause
        of 50 ms is a request timeout)."""
        self.go.set()
        if good_every_period:
            every_period(self.duration, lambda k: v.good(5.0),
                         also_while=lambda: not self.done.is_set())
        self.done.wait(60)
        v.junk += self.sent.value
        return self.sent.value / self.duration

    def join(self):
        self.p.join()


def run_bad(v, kind):
    v.wait_for_ecu()
    if kind == "flood":
        jammers = {ph: Jammer(v.channel, PHASES[ph], 10000) for ph in "BC"}
    marks = {}
    every_period(0.1, lambda k: v.good(0.0, kind=0))
    marks["A"] = time.time()
    every_period(PHASES["A"], lambda k: v.good(5.0))
    marks["B"] = time.time()
    rates = {}
    if kind == "flood":
        rates["B"] = jammers["B"].run(v, True)
    else:
        def mixed(k):
            v.good(5.0)
            if k % 2 == 0 or kind == "repeat":
                bad_frame(v, kind, k, alone=False)
        every_period(PHASES["B"], mixed)
    marks["C"] = time.time()
    if kind == "flood":
        rates["C"] = jammers["C"].run(v, False)
        marks["C_end"] = time.time()
    else:
        every_period(PHASES["C"], lambda k: bad_frame(v, kind, k, alone=True))
    marks["D"] = time.time()
    every_period(PHASES["D"], lambda k: v.good(5.0))
    marks["end"] = time.time()
    if kind == "flood":
        for j in jammers.values():
            j.join()
    last_good = max(s["t"] for s in v.sent if s["what"] == "good" and s["t"] < marks["C"])
    return {"marks": marks, "last_good_before_C": last_good, "flood_rate_hz": rates,
            "junk_sent": v.junk}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["aeb", "bad"])
    ap.add_argument("arg")
    ap.add_argument("--channel", default="239.74.163.2")
    ap.add_argument("--idle", type=float, default=0.3)
    ap.add_argument("--tail", type=float, default=0.3)
    a = ap.parse_args()
    random.seed(14)
    v = Vehicle(a.channel)
    try:
        out = run_aeb(v, a.arg, a.idle, a.tail) if a.mode == "aeb" else run_bad(v, a.arg)
    finally:
        v.close()
    out["status"] = v.status
    out["undecodable_status"] = v.undecodable
    out["sent"] = v.sent
    json.dump(out, sys.stdout)
    print(flush=True)


if __name__ == "__main__":
    main()
