"""`ehctl hil` leaves nothing behind (issue 13 item 6): killed with SIGKILL, its nodes
die with it (PR_SET_PDEATHSIG) and its janitor removes the network namespace and the
temporary folder, all within 2 s; a namespace and folder left by a run that died before
its janitor could act are removed by the next run."""
import os
import signal
import subprocess
import tempfile
import time
from pathlib import Path

from conftest import EHCTL


def namespaces():
    out = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    return {line.split()[0] for line in out.splitlines() if line.strip()}


def alive(pid):
    """The process exists and is not a zombie (an exited child not yet reaped)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rindex(")") + 2] != "Z"


def descendants(root):
    """PID -> command line of every process below `root`."""
    parent = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
                parent[int(d.name)] = int(stat[stat.rindex(")") + 2:].split()[1])
            except (OSError, ValueError, IndexError):
                pass
    out, frontier = {}, {root}
    while frontier:
        kids = {p for p, pp in parent.items() if pp in frontier and p not in out}
        for k in kids:
            try:
                out[k] = (Path(f"/proc/{k}/cmdline").read_bytes().replace(b"\0", b" ").decode())
            except OSError:
                out[k] = ""
        frontier = kids
    return out


def test_kill_9_of_ehctl_hil_leaves_no_namespace_process_or_folder(tmp_path):
    hil = subprocess.Popen([str(EHCTL), "hil", "--scenario", "ehb-pedal", "--mode", "realtime",
                            "--duration", "30"], stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
    ns, work = f"ehctl-{hil.pid}", Path(tempfile.gettempdir()) / f"ehctl-hil-{hil.pid}"
    try:
        give_up = time.monotonic() + 20
        while time.monotonic() < give_up:
            procs = descendants(hil.pid)
            if (any("plant_node" in c for c in procs.values()) and
                    any("controller_node" in c for c in procs.values())):
                break
            time.sleep(0.05)
        else:
            raise AssertionError(f"the nodes did not start: {descendants(hil.pid)}")
        assert ns in namespaces() and work.is_dir() and (work / "key").exists()
        assert (work / "key").stat().st_mode & 0o777 == 0o600
        time.sleep(0.3)
        procs = descendants(hil.pid)  # nodes, `ip`-less by now, and the janitor
        hil.send_signal(signal.SIGKILL)
        hil.wait()
        t_kill = time.monotonic()
        while time.monotonic() - t_kill < 2.0:
            if (ns not in namespaces() and not work.exists() and
                    not any(alive(p) for p in procs)):
                break
            time.sleep(0.02)
        left = {p: c for p, c in procs.items() if alive(p)}
        assert ns not in namespaces(), "namespace left behind"
        assert not work.exists(), "folder left behind"
        assert not left, f"processes left behind: {left}"
    finally:
        for p in descendants(hil.pid):
            try:
                os.kill(p, signal.SIGKILL)
            except OSError:
                pass
        subprocess.run(["ip", "netns", "del", ns], capture_output=True)


def test_a_stale_namespace_and_folder_of_a_killed_run_are_removed(tmp_path):
    dead = subprocess.Popen(["true"])
    dead.wait()  # its PID runs no more
    ns = f"ehctl-{dead.pid}"
    work = Path(tempfile.gettempdir()) / f"ehctl-hil-{dead.pid}"
    subprocess.run(["ip", "netns", "add", ns], check=True, capture_output=True)
    work.mkdir(exist_ok=True)
    (work / "plant.json").write_text("{}")
    try:
        r = subprocess.run([str(EHCTL), "hil", "--scenario", "ehb-rect", "--duration", "0.05"],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr
        assert ns not in namespaces() and not work.exists()
        assert f"removed namespace {ns}" in r.stderr
    finally:
        subprocess.run(["ip", "netns", "del", ns], capture_output=True)
