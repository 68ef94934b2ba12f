"""Bad CAN traffic against the running ECU (controller_node --can), one test per kind.
Each run (can_vehicle.py `bad KIND`): phase A good 5 MPa requests; phase B the bad
traffic mixed with the good frames: each bad frame is rejected (its fault bit in the
status frames) and the request holds; phase C the bad traffic alone: no usable
request, so after the 50 ms timeout the request ramps down at 20 MPa/s and then the
driver pedal alone commands (mode RampDown, then DriverPedal), within the stated
times; phase D good frames again: followed again. No process crashes."""
import pytest

import can_rig
from ehctl_can_gateway import LATE_S as GATEWAY_LATE_S

TIMEOUT_S, RAMP_MPA_S, REQUEST_MPA, STATUS_PERIOD_S = 0.050, 20.0, 5.0, 0.010
MODE_DRIVER, MODE_REQUEST, MODE_RAMP = 1, 2, 3
# Scheduling slack on a shared 2-core machine: the sender, the gateway and the nodes
# are all ordinary processes.
SLACK_S = 0.040

# kind -> (status fault bit, controller count that must grow)
KINDS = {
    "crc": ("EhbSt_FaultCrc", "wrong_crc"),
    "repeat": ("EhbSt_FaultCounter", "wrong_counter"),
    "skip": ("EhbSt_FaultCounter", "wrong_counter"),
    "dlc": ("EhbSt_FaultDlc", "wrong_length"),
    "unknown": ("EhbSt_UnknownIdSeen", "unknown_id"),
    "range": ("EhbSt_FaultRange", "out_of_range"),
    "type3": ("EhbSt_FaultRange", "out_of_range"),
    "flood": (None, "garbage_or_rejected"),
    "silent": (None, None),
}


def _between(status, t0, t1):
    return [s for s in status if t0 <= s["t"] < t1]


def _delivery_gap_bound_s(v, gw, t0, t1):
    """An upper bound on the longest time the ECU went without a good frame in [t0, t1]
    for reasons outside it: the longest gap between the vehicle's good sends (from the
    last one before t0 to t1) plus the gateway's worst forwarding lag there (arrival
    gap <= send gap + lag). Both are ordinary Python processes; under the flood on two
    cores they can fall behind."""
    good = [s["t"] for s in v["sent"] if s["what"] == "good"]
    sends = [t for t in good if t < t0][-1:] + [t for t in good if t0 <= t < t1] + [t1]
    send_gap = max(b - a for a, b in zip(sends, sends[1:]))
    lags = [lag_ms / 1e3 for stamp, lag_ms in gw["late_forwards"] if t0 <= stamp < t1]
    # frames forwarded faster than LATE_S are not listed
    return send_gap, max(lags, default=GATEWAY_LATE_S)


@pytest.mark.parametrize("kind", list(KINDS))
def test_bad_traffic_is_rejected_and_the_request_falls_back(netns, tmp_path, host_stalls, kind):
    with host_stalls() as stalls:
        v, ctl, gw = can_rig.run(netns, tmp_path, ["bad", kind])
    status, m = v["status"], v["marks"]
    bit, count = KINDS[kind]
    assert all(s["crc_ok"] for s in status), "an EhbStatus with a wrong CRC"
    assert v["undecodable_status"] == 0
    can = ctl["can"]
    print(f"{kind}: gateway {gw}; ECU {can}; vehicle rates {v['flood_rate_hz']}")

    a = _between(status, m["B"] - 0.1, m["B"])
    b = _between(status, m["B"] + STATUS_PERIOD_S, m["C"])
    c = _between(status, m["C"], m["D"])
    d = _between(status, m["D"] + 0.1, m["end"] + 0.04)
    assert a and b and c and d

    # Each bad frame is judged and counted, whatever the timing: its fault bit is set
    # while it comes (B) and while it comes alone (C).
    if kind == "flood":
        for fault in ("EhbSt_FaultCrc", "EhbSt_FaultDlc", "EhbSt_UnknownIdSeen"):
            assert any(s[fault] for s in b), fault
    if bit:
        assert any(s[bit] for s in b), f"{bit} never set while the bad frames came"
        assert any(s[bit] for s in c)
    good = sum(1 for s in v["sent"] if s["what"] == "good")
    if count == "garbage_or_rejected":
        rejected = sum(can[k] for k in ("garbage", "wrong_crc", "wrong_counter", "wrong_length",
                                        "out_of_range", "unsupported", "unknown_id"))
        print(f"flood: {v['junk_sent']} junk frames, {v['flood_rate_hz']} Hz; ECU rejected "
              f"{rejected}; gateway {gw}; ECU {can}")
        # every frame that reached the ECU was judged; only good ones were used
        assert can["frames"] == rejected + can["used"] + can["initial"]
        assert can["used"] <= good
        # (LCM drops what a subscriber's queue cannot hold: on a loaded host a little
        # of the flood may not arrive)
        assert rejected >= 0.9 * v["junk_sent"], "the flood did not reach the ECU"
    elif count:
        assert can[count] > 0, can
    # C: no usable request: the timeout fires, the request ramps down, the pedal rules
    first_ramp = next(s for s in c if s["EhbSt_Mode"] == MODE_RAMP)
    assert first_ramp["EhbSt_FaultTimeout"]
    first_pedal = next(s for s in c if s["t"] > first_ramp["t"] and s["EhbSt_Mode"] == MODE_DRIVER)
    assert not first_pedal["EhbSt_RequestActive"] and first_pedal["EhbSt_FaultTimeout"]
    assert can["timeouts"] >= 1
    # D: usable frames again: followed again.
    assert d[-1]["EhbSt_Mode"] == MODE_REQUEST
    assert not d[-1]["EhbSt_FaultTimeout"]

    send_gap, lag = _delivery_gap_bound_s(v, gw, m["B"], m["C"])
    left = next((s["t"] - m["B"] for s in b if s["EhbSt_Mode"] != MODE_REQUEST), None)
    print(f"B: longest gap between good sends {send_gap * 1e3:.1f} ms, gateway lag up to "
          f"{lag * 1e3:.1f} ms (max over the run {gw['max_forward_lag_ms']} ms); request "
          f"mode left at B + {left} s")

    # What follows is timing: a host that takes a CPU away for longer than the plant's
    # watchdog (5 ms) makes the plant fail safe, and a stalled sender misses its period.
    stalls.skip_unless_quiet(4, "pressure holding and fall-back timing under bad CAN traffic")
    # A: the good request is followed.
    assert all(s["EhbSt_Mode"] == MODE_REQUEST for s in a), a
    assert a[-1]["EhbSt_MeasuredPressure"] == pytest.approx(REQUEST_MPA, abs=0.2)
    # B: bad frames among good ones are ignored; the request holds, if the chain to the
    # ECU delivered good frames within the timeout (less 10 ms for LCM and the ECU's
    # 1 ms tick): judged on the measured bound, else reported with it.
    if send_gap + lag > TIMEOUT_S - 0.010:
        pytest.skip(f"the Python vehicle and gateway fell behind on this host ({kind}): good "
                    f"frames up to {send_gap * 1e3:.0f} ms apart, forwarded up to "
                    f"{lag * 1e3:.0f} ms late; the ECU's {TIMEOUT_S * 1e3:.0f} ms timeout "
                    f"may rightly fire; ECU {can}")
    assert all(s["EhbSt_Mode"] == MODE_REQUEST for s in b), [s["EhbSt_Mode"] for s in b]
    assert all(abs(s["EhbSt_MeasuredPressure"] - REQUEST_MPA) < 0.3 for s in b)
    assert not any(s["EhbSt_FaultTimeout"] for s in b)
    if count == "garbage_or_rejected":
        assert can["used"] >= good - 5, "good frames lost"
    # C: timeout, ramp and driver pedal within the stated times
    t_last = v["last_good_before_C"]
    ramp_start_due = t_last + TIMEOUT_S
    assert ramp_start_due - SLACK_S <= first_ramp["t"] <= ramp_start_due + STATUS_PERIOD_S + SLACK_S
    pedal_due = ramp_start_due + REQUEST_MPA / RAMP_MPA_S
    assert pedal_due - SLACK_S <= first_pedal["t"] <= pedal_due + STATUS_PERIOD_S + SLACK_S, (
        first_pedal["t"] - t_last)
    # the ramp: pressure halfway down about halfway through it
    mid = min(c, key=lambda s: abs(s["t"] - (ramp_start_due + pedal_due) / 2))
    assert mid["EhbSt_MeasuredPressure"] == pytest.approx(REQUEST_MPA / 2, abs=0.8)
    assert c[-1]["EhbSt_MeasuredPressure"] < 0.2
    if count == "garbage_or_rejected" and v["junk_sent"] < 6000:
        # The jammer (a Python process sending through python-can) aims at 10 kHz, 8000
        # frames in B and C; all held above, but under a weaker flood than aimed at.
        pytest.skip(f"everything held, but the jammer reached only {v['junk_sent']} frames "
                    f"(< 6000; rates {v['flood_rate_hz']} Hz) on this host")
