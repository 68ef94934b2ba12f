"""The hostile-process suite (issue 13 item 7): a third process on the bus of a run,
inside the test's own network namespace, without the run's key. It forges commands
echoing each sample, forges controller heartbeats, replays the real messages, forges
samples jumping ahead within the sequence window, or floods all of these. For both
plants: a lockstep run gives the result of the undisturbed run, a realtime run stays
within its miss budget, and what the intruder sent is counted in the nodes' summaries,
each in its category. Short runs (EHB ehb-rect 1.5 s, EHS ehs-square 1 s) keep it quick."""
import json

import pytest

from conftest import read_json, wait_ready

PLANTS = {"ehb": ("ehb-rect",), "ehs": ("ehs-square", "--duration", "1")}
TICKS = {"ehb": 1500, "ehs": 1001}
ATTACKS = ["commands", "heartbeats", "replay", "jumps", "flood"]
# realtime: an attack may cost at most 10 % of the ticks beyond the undisturbed run's misses
MISS_BUDGET = 0.10


def run(netns, tmp_path, plant, mode, attack=None, tag="run"):
    """One run of `plant` in `mode`, with the intruder playing `attack` (None: alone);
    returns (plant summary, controller summary, what the intruder sent)."""
    scenario = PLANTS[plant]
    agent = None
    if attack:
        agent = netns.agent("hostile", 30, "--plant", plant, "--attack", attack, signed=False)
        wait_ready(agent)
    # realtime as `ehctl hil --rt` runs it: SCHED_FIFO, plant on CPU 0, controller on 1
    rt = ["--rt", "--cpu"] if mode == "realtime" else []
    controller = netns.node("controller_node", "--scenario", scenario[0], *rt, *(["1"] if rt else []),
                            "--summary", tmp_path / f"{tag}-c.json")
    p = netns.node("plant_node", "--scenario", *scenario, "--mode", mode, *rt, *(["0"] if rt else []),
                   "--summary", tmp_path / f"{tag}-p.json")
    out, err = p.communicate(timeout=120)
    assert p.returncode == 0, err
    sent = json.loads(agent.communicate(timeout=30)[0].splitlines()[-1]) if agent else {}
    netns.stop(controller)
    assert controller.returncode == 0, controller.stderr.read() if controller.stderr else ""
    return read_json(tmp_path / f"{tag}-p.json"), read_json(tmp_path / f"{tag}-c.json"), sent


@pytest.fixture(scope="module")
def undisturbed():
    return {}


def undisturbed_metrics(cache, netns, tmp_path, plant):
    if plant not in cache:
        p, c, _ = run(netns, tmp_path, plant, "lockstep", tag="alone")
        assert p["rejected_messages"] == c["rejected_messages"] == 0
        cache[plant] = p["metrics"]
    return cache[plant]


def check_counted(attack, p, c, sent):
    """Each forged or copied message is counted where it was aimed, in its category, and
    nothing else is rejected; at most what was sent (UDP may drop some of a flood, and
    what is still queued when the run ends is never read)."""
    pr, cr = p["rejected"], c["rejected"]
    assert p["authenticated"] and c["authenticated"]
    unexpected = {k: v for k, v in {**{"p_" + k: v for k, v in pr.items()},
                                    **{"c_" + k: v for k, v in cr.items()}}.items()
                  if v and k not in {"p_unauthenticated", "p_replayed", "c_unauthenticated",
                                     "c_replayed", "p_stale"}}
    assert not unexpected, unexpected
    if attack == "commands":
        assert 0.8 * sent["commands"] <= pr["unauthenticated"] <= sent["commands"], (pr, sent)
    if attack == "heartbeats":
        assert 0.8 * sent["heartbeats_in_run"] <= pr["unauthenticated"] <= sent["heartbeats"], (
            pr, sent)
    if attack == "jumps":
        assert 0.8 * sent["jumps"] <= cr["unauthenticated"] <= sent["jumps"], (cr, sent)
    if attack == "replay":
        assert 0.8 * sent["replayed"] <= pr["replayed"] + cr["replayed"] <= sent["replayed"], (
            pr, cr, sent)
    if attack == "flood":
        assert pr["unauthenticated"] > 0 and cr["unauthenticated"] > 0
        assert pr["replayed"] + cr["replayed"] > 0
        assert pr["unauthenticated"] <= sent["commands"] + sent["heartbeats"]
        assert cr["unauthenticated"] <= sent["jumps"]


@pytest.mark.parametrize("attack", ATTACKS)
@pytest.mark.parametrize("plant", sorted(PLANTS))
def test_lockstep_under_attack_equals_the_undisturbed_run(netns, tmp_path, undisturbed, plant,
                                                          attack):
    expected = undisturbed_metrics(undisturbed, netns, tmp_path, plant)
    p, c, sent = run(netns, tmp_path, plant, "lockstep", attack)
    assert max(sent.values()) >= 10, sent  # the attack happened
    assert p["ticks"] == p["commands_applied"] == TICKS[plant] and p["deadline_misses"] == 0, p
    assert c["missed_samples"] == 0, (c["missed_samples"], c["commands_resent"], p["samples_resent"], c["rejected"], p["rejected"])
    assert p["metrics"] == expected
    assert p["watchdog_trips"] == 0
    check_counted(attack, p, c, sent)
    assert p["rejected"]["stale"] == 0  # a forged message never moved the slot


@pytest.mark.parametrize("attack", ATTACKS)
@pytest.mark.parametrize("plant", sorted(PLANTS))
def test_realtime_under_attack_stays_within_its_miss_budget(netns, tmp_path, host_stalls, plant,
                                                            attack):
    # The budget: the misses of an undisturbed run just before, plus 10 % of the ticks.
    # Misses that a host stall explains (host_stall_monitor: the hypervisor took a CPU
    # away while the tick was open) are no controller's doing and are left out of both.
    with host_stalls() as alone_stalls:
        alone, _, _ = run(netns, tmp_path, plant, "realtime", tag="alone")
    with host_stalls() as stalls:
        p, c, sent = run(netns, tmp_path, plant, "realtime", attack)
    assert max(sent.values()) >= 10, sent  # the attack happened
    assert p["ticks"] == TICKS[plant]
    missed, missed_alone = stalls.unexplained_misses(p), alone_stalls.unexplained_misses(alone)
    assert len(missed) <= len(missed_alone) + MISS_BUDGET * p["ticks"], (
        len(missed), len(missed_alone), p["deadline_misses"], alone["deadline_misses"],
        stalls.describe())
    # the bulk of the round trip (which host stalls leave alone) keeps half the period
    # free: a flood costs the nodes MAC checks (median 53 -> 184 µs measured), not ticks
    assert p["rtt_us"]["p50"] < 500, (p["rtt_us"], alone["rtt_us"])
    check_counted(attack, p, c, sent)


@pytest.mark.parametrize("plant", sorted(PLANTS))
def test_forged_heartbeats_do_not_start_the_plant_without_a_controller(netns, tmp_path, plant):
    agent = netns.agent("hostile", 1.5, "--plant", plant, "--attack", "heartbeats", signed=False)
    wait_ready(agent)
    p = netns.node("plant_node", "--scenario", *PLANTS[plant], "--wait-controller", "1")
    out, err = p.communicate(timeout=30)
    agent.communicate(timeout=30)
    assert p.returncode == 1 and "no controller status" in err, err
