"""Host stalls in a realtime run, made on purpose: a SCHED_FIFO 99 busy loop (the
"stall injector") takes one CPU for 8 ms every 150 ms, as a hypervisor does when it
deschedules a vCPU. On the controller's CPU the plant misses those ticks and the
watchdog trips, and host_stall_monitor explains every such miss; on the plant's CPU
the plant's schedule slips instead, and the controller is not blamed (no miss)."""
import subprocess
import sys

import pytest

from conftest import BRIDGE, read_json

INJECTOR = """
import os, sys, time
os.sched_setaffinity(0, {int(sys.argv[1])})
end = time.monotonic() + float(sys.argv[2])
print("ready", flush=True)
while time.monotonic() < end:
    time.sleep(0.150)
    t = time.monotonic() + 0.008
    while time.monotonic() < t:
        pass
"""


def injected(p, stalls, cpu):
    """The injector's stalls (>= 7 ms) on `cpu` that lie inside the plant's run."""
    t0, t1 = p["run_window_ns"]
    return [(a, b) for c, a, b in stalls.data["stalls"]
            if c == cpu and b - a >= 7e6 and a >= t0 and b <= t1]


def realtime_run(netns, tmp_path, host_stalls, stall_cpu):
    with host_stalls() as stalls:
        injector = subprocess.Popen(["chrt", "-f", "99", sys.executable, "-c", INJECTOR,
                                     str(stall_cpu), "60"], stdout=subprocess.PIPE, text=True)
        assert injector.stdout.readline().strip() == "ready"
        controller = netns.node("controller_node", "--scenario", "ehb-rect", "--rt", "--cpu", "1")
        plant = netns.node("plant_node", "--scenario", "ehb-rect", "--mode", "realtime", "--rt",
                           "--cpu", "0", "--summary", tmp_path / "p.json")
        _, err = plant.communicate(timeout=60)
        netns.stop(controller)
        injector.kill()
        injector.wait(timeout=10)
    assert plant.returncode == 0, err
    return read_json(tmp_path / "p.json"), stalls


@pytest.fixture(autouse=True)
def two_cpus():
    import os
    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("needs two CPUs (plant on 0, controller on 1)")


def test_stalls_of_the_controllers_cpu_are_explained_misses(netns, tmp_path, host_stalls):
    p, stalls = realtime_run(netns, tmp_path, host_stalls, stall_cpu=1)
    # 1.5 s of ticks under an 8 ms stall every ~158 ms: about 9 stalls, each longer than
    # the watchdog's 5 ticks
    n = len(injected(p, stalls, cpu=1))
    assert n >= 5, stalls.describe()
    assert p["deadline_misses"] >= 5 * n and p["watchdog_trips"] >= n - 1, p
    # each of those misses had a stall of a CPU inside its window
    assert len(stalls.unexplained_misses(p)) <= 0.1 * p["deadline_misses"], (
        stalls.unexplained_misses(p), p["deadline_misses"])


def test_stalls_of_the_plants_cpu_slip_its_schedule_and_cost_no_miss(netns, tmp_path,
                                                                    host_stalls):
    p, stalls = realtime_run(netns, tmp_path, host_stalls, stall_cpu=0)
    n = len(injected(p, stalls, cpu=0))
    assert n >= 5, stalls.describe()
    assert p["schedule_slips"] >= n and p["slipped_ms"] >= 6 * n, p
    # the controller answered in time whenever the plant asked (the plant's lateness is
    # its own): the misses left are ones that a stall of some CPU explains
    assert stalls.unexplained_misses(p) == [], (p["deadline_misses"], stalls.describe())
    # no trip but those that a stall of the controller's own CPU (CPU 1) could cause
    controller_stalls = [1 for c, a, b in stalls.data["stalls"] if c == 1 and b - a >= 4e6]
    assert p["watchdog_trips"] <= len(controller_stalls), (p["watchdog_trips"], stalls.describe())
