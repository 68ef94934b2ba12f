"""Fixtures for the bridge's process tests: the built executables, and a private
network namespace per test (created and removed here) so LCM multicast stays on its
loopback, with a MAC key of its own that the nodes it starts are given. Needs root
for `ip netns`."""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

# The EHB runs identify their compensator on the simulated rig first and cache it
# (sim/ehb_rig_identification.hpp): one cache per test session, shared by its runs.
if not os.environ.get("EHCTL_CACHE_DIR"):
    import atexit as _atexit
    import shutil as _shutil
    import tempfile as _tempfile
    os.environ["EHCTL_CACHE_DIR"] = _tempfile.mkdtemp(prefix="ehctl-cache-")
    _atexit.register(_shutil.rmtree, os.environ["EHCTL_CACHE_DIR"], True)

REPO = Path(os.environ.get("EHCTL_REPO_ROOT", Path(__file__).resolve().parents[3]))
BUILD = Path(os.environ.get("EHCTL_BUILD_DIR", REPO / "build"))
BRIDGE = BUILD / "bridge"
EHCTL = Path(os.environ.get("EHCTL_BIN", BUILD / "src" / "ehctl"))
AGENT = Path(__file__).with_name("lcm_agent.py")
URL = "udpm://239.255.76.67:7667?ttl=0"
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import hil_auth  # noqa: E402

# The channels and fail-safe mode of each plant on the bus.
PLANT = {"ehb": {"sensors": "EHCTL_EHB_SENSORS", "command": "EHCTL_EHB_COMMAND",
                 "status": "EHCTL_EHB_PLANT_STATUS", "fail_safe_mode": 3},
         "ehs": {"sensors": "EHCTL_EHS_SENSORS", "command": "EHCTL_EHS_COMMAND",
                 "status": "EHCTL_EHS_PLANT_STATUS", "fail_safe_mode": 1}}


def make_key_file(directory):
    path = Path(directory) / "hil.key"
    hil_auth.write_key(path, os.urandom(hil_auth.KEY_BYTES))
    return path


def _ip(*args):
    subprocess.run(["ip", *args], check=True, capture_output=True, text=True)


class Namespace:
    def __init__(self, name, key_file):
        self.name = name
        self.key_file = key_file  # the MAC key of the nodes started here
        self.procs = []

    def popen(self, *argv, **kw):
        kw.setdefault("stdout", subprocess.PIPE)
        kw.setdefault("stderr", subprocess.PIPE)
        kw.setdefault("text", True)
        # stop() ends a process with SIGINT (a Python logger then closes its file); a
        # suite started in the background (`cmd &`) inherits SIGINT ignored: restore it.
        kw.setdefault("preexec_fn", lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        p = subprocess.Popen(["ip", "netns", "exec", self.name, *map(str, argv)], **kw)
        self.procs.append(p)
        return p

    def node(self, name, *args, url=URL):
        return self.popen(BRIDGE / name, "--lcm-url", url, "--key-file", self.key_file, *args)

    def agent(self, *args, signed=True):
        """An LCM agent; `signed`: with the run's key (else a stranger without it)."""
        env = dict(os.environ, PYTHONPATH=str(BRIDGE / "python"))
        key = ["--key-file", self.key_file] if signed else []
        return self.popen(sys.executable, AGENT, "--lcm-url", URL, *key, *args, env=env)

    def stop(self, p, sig=signal.SIGINT, timeout=5):
        """Stop one process this test started (by PID) and return its output."""
        if p.poll() is None:
            p.send_signal(sig)
        try:
            out, err = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            out, err = p.communicate()
        return out, err


@pytest.fixture(scope="session", autouse=True)
def remove_stale_test_namespaces():
    """A test session killed by SIGKILL/SIGTERM leaves its namespaces (ehctl-t<pid>-N)
    behind: remove those whose session process has ended."""
    r = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True)
    for line in r.stdout.splitlines():
        name = line.split()[0] if line.split() else ""
        if name.startswith("ehctl-t") and "-" in name[7:]:
            pid = name[7:].split("-")[0]
            if pid.isdigit() and not os.path.exists(f"/proc/{pid}"):
                subprocess.run(["ip", "netns", "del", name], capture_output=True)


@pytest.fixture
def netns(request):
    name = f"ehctl-t{os.getpid()}-{abs(hash(request.node.name)) % 100000}"
    try:
        _ip("netns", "add", name)
    except (subprocess.CalledProcessError, FileNotFoundError) as e:
        pytest.fail(f"cannot create network namespace {name} (needs root): {e}")
    keys = tempfile.TemporaryDirectory(prefix="ehctl-key-")
    try:
        _ip("-n", name, "link", "set", "lo", "up")
        _ip("-n", name, "link", "set", "lo", "multicast", "on")
        _ip("-n", name, "route", "add", "224.0.0.0/4", "dev", "lo")
        ns = Namespace(name, make_key_file(keys.name))
        yield ns
    finally:
        keys.cleanup()
        for p in getattr(locals().get("ns"), "procs", []):
            if p.poll() is None:
                p.kill()
                p.wait()
        subprocess.run(["ip", "netns", "del", name], capture_output=True)


STALL_MONITOR = BRIDGE / "host_stall_monitor"


class HostStalls:
    """What bridge/src/host_stall_monitor saw over one realtime run: the intervals in
    which the host took a CPU away (a SCHED_FIFO 99 thread on each CPU woke more than
    its threshold late). A deadline miss whose window [sample published, deadline]
    meets one of them is one no controller could have met on this host; a miss that
    meets none is the bridge's (or an attack's) doing."""

    def __init__(self, tmp_dir):
        self.path = Path(tmp_dir) / f"stalls-{time.monotonic_ns()}.json"
        self.proc = None
        self.data = None

    def __enter__(self):
        self.proc = subprocess.Popen([str(STALL_MONITOR), "--out", str(self.path)],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        assert self.proc.stdout.readline().strip() == "ready", self.proc.stderr.read()
        return self

    def __exit__(self, *exc):
        self.proc.send_signal(signal.SIGINT)
        _, err = self.proc.communicate(timeout=10)
        assert self.proc.returncode == 0, err
        self.data = read_json(self.path)
        return False

    @property
    def intervals(self):
        return [(a, b) for _, a, b in self.data["stalls"]]

    def longest_ms(self):
        return max((b - a for a, b in self.intervals), default=0) * 1e-6

    def explains(self, start_ns, end_ns):
        return any(a < end_ns and b > start_ns for a, b in self.intervals)

    def unexplained_misses(self, plant_summary):
        """The plant's missed ticks that no host stall explains."""
        return [k for k, pub, deadline in plant_summary["missed_windows_ns"]
                if not self.explains(pub, deadline)]

    def describe(self):
        cpus = ", ".join(f"CPU {c['cpu']}: {c['stalls']} stalls, longest "
                         f"{c['longest_stall_us'] / 1e3:.1f} ms" for c in self.data["cpus"])
        return f"host_stall_monitor (> {self.data['threshold_us']:.0f} µs late): {cpus}"

    def skip_unless_quiet(self, max_ms, what):
        """Skip the rest of a test whose claim (`what`) needs a host that kept every CPU
        for the run (no stall longer than `max_ms`); what was asserted before stands."""
        if self.longest_ms() > max_ms:
            pytest.skip(f"{what}: not judged, the host took a CPU away for "
                        f"{self.longest_ms():.1f} ms during the run (> {max_ms} ms); "
                        + self.describe())


@pytest.fixture
def host_stalls(tmp_path):
    """`with host_stalls() as s:` around a realtime run; then s.unexplained_misses(...)."""
    return lambda: HostStalls(tmp_path)


@pytest.fixture
def ehctl():
    def run(*args, **kw):
        return subprocess.run([str(EHCTL), *map(str, args)], capture_output=True, text=True,
                              timeout=kw.pop("timeout", 120), **kw)
    return run


def wait_ready(p, timeout=5.0):
    """Agents print 'ready' once subscribed."""
    line = p.stdout.readline()
    assert line.strip() == "ready", (line, p.stderr.read() if p.poll() is not None else "")


def read_json(path):
    return json.loads(Path(path).read_text(encoding="utf-8"))


MODE_NAMES = {0: "active", 1: "brake_by_wire"}


def kill_9_and_restart_controller(netns, tmp_path, scenario, plant, kill_after_s, working_mode=0):
    """A realtime run of `scenario` whose controller_node is killed with SIGKILL after
    `kill_after_s` and restarted 0.6 s later: the plant reports the fail-safe (its
    fail-safe mode, watchdog tripped after 5 silent ticks) within the watchdog time,
    keeps publishing its sensor channel, and is back in its working mode (0 active; the
EHB under the pedal runs brake-by-wire, 1) after the restart."""
    fail_safe_mode = PLANT[plant]["fail_safe_mode"]
    # The controller identifies its compensator on the simulated rig before its first
    # command (seconds, then cached): run that first, so kill_after_s counts from a
    # controller that is already answering, whatever ran before this test.
    warm = subprocess.run([str(EHCTL), "sim", scenario, "--json", os.devnull],
                          capture_output=True, text=True, timeout=120)
    assert warm.returncode == 0, warm.stderr
    watcher = netns.agent("watch", 3.5, "--plant", plant)
    wait_ready(watcher)
    # Both nodes at SCHED_FIFO, as `ehctl hil --rt` runs them: the claims are the plant's,
    # and a controller left at the normal class answered late on a loaded CI host (98
    # watchdog trips before the kill in one run), which is not what this test is about.
    controller = netns.node("controller_node", "--scenario", scenario, "--rt")
    with HostStalls(tmp_path) as stalls:
        plant = netns.node("plant_node", "--scenario", scenario, "--mode", "realtime", "--rt",
                           "--duration", "3", "--watchdog-ticks", "5",
                           "--summary", tmp_path / "plant.json")
        time.sleep(kill_after_s)
        # The kill happened between these two times: this normal-class process can lose
        # the CPU to the SCHED_FIFO nodes on either side of the signal (fresh-clone CI:
        # the fail-safe stamped before a time taken after it; 134 ms between a time
        # taken before it and the fail-safe).
        t_kill = time.monotonic()
        controller.send_signal(signal.SIGKILL)
        t_killed = time.monotonic()
        controller.wait()
        time.sleep(0.6)
        t_restart = time.monotonic()
        again = netns.node("controller_node", "--scenario", scenario, "--rt")
        out, err = plant.communicate(timeout=10)
    assert plant.returncode == 0, err
    netns.stop(again)
    seen = json.loads(watcher.communicate(timeout=10)[0].splitlines()[-1])
    status, sensors = seen["status"], seen["sensor_times"]
    before = [s for s in status if s["t"] < t_kill]
    assert any(s["mode"] == working_mode for s in before)  # while the controller ran
    fail_safe = [s for s in status if s["t"] >= t_kill and s["mode"] == fail_safe_mode]
    assert fail_safe, "no fail-safe status after kill -9"
    # the plant kept publishing sensors while the controller was dead
    dead = [t for t in sensors if t_killed + 0.05 < t < t_restart]
    assert len(dead) > 400
    resumed = [s for s in status if s["t"] > t_restart and s["mode"] == working_mode]
    assert resumed, "not active again after the restart"
    summary = read_json(tmp_path / "plant.json")
    assert summary["watchdog_trips"] >= 1 and summary["final_mode"] == MODE_NAMES[working_mode]
    # Timing: a host stall longer than the watchdog trips it on its own, and a stalled
    # watcher sees the status late.
    stalls.skip_unless_quiet(4, "the fail-safe within the watchdog time of the kill")
    assert before[-1]["mode"] == working_mode
    first = fail_safe[0]
    assert first["tripped"] and first["since"] == 5
    assert first["t"] - t_killed < 0.05, "fail-safe later than the watchdog time (5 ms) + slack"
    return summary
