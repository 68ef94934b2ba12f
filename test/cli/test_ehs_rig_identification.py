"""No plant truth reaches the EHS compensator: `ehctl sim` uses, field by field, what
`ehctl identify rig ehs` writes on the same plant, and a change of the true friction
reaches the compensator only through that identification."""
import json

import pytest
import yaml

FIELDS = ("f_c", "f_s", "v_s", "sigma0", "sigma1", "sigma2")
TABLE2_POSITIVE_F_C = 163.152  # the plant's default true F_c+ (paper B Table 2)


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("EHCTL_CACHE_DIR", str(tmp_path / "cache"))


def identified(ehctl, tmp_path, name, *sets):
    out = tmp_path / name
    r = ehctl("identify", "rig", "ehs", "--out", out, *sets)
    assert r.returncode == 0, r.stderr
    comp = yaml.safe_load(out.read_text())["controller"]["compensator"]
    return comp


def used_by_sim(ehctl, tmp_path, *args):
    out = tmp_path / "sim.json"
    r = ehctl("sim", "ehs-sine", "--json", out, *args)
    assert r.returncode == 0, r.stderr
    return json.loads(out.read_text())["compensator"]


def assert_same(file_comp, sim_comp):
    for branch in ("positive", "negative"):
        for f in FIELDS:
            assert sim_comp[branch][f] == file_comp[branch][f], (branch, f)


def test_sim_uses_the_identified_compensator_field_by_field(ehctl, tmp_path):
    comp = identified(ehctl, tmp_path, "comp.yaml")
    assert_same(comp, used_by_sim(ehctl, tmp_path))  # identified first (then cached)
    assert_same(comp, used_by_sim(ehctl, tmp_path))  # from the cache
    assert_same(comp, used_by_sim(ehctl, tmp_path, "--compensator", tmp_path / "comp.yaml"))
    # Identified, not copied: no field equals the plant's true (Table 2) value.
    assert comp["positive"]["f_c"] != TABLE2_POSITIVE_F_C
    assert comp["positive"]["f_c"] == pytest.approx(TABLE2_POSITIVE_F_C, rel=0.1)


def test_a_true_friction_change_reaches_the_compensator_only_through_identification(
        ehctl, tmp_path):
    base = identified(ehctl, tmp_path, "base.yaml")
    key = "plant.friction.positive.f_c=220"
    changed = identified(ehctl, tmp_path, "changed.yaml", "--set", key)
    sim_comp = used_by_sim(ehctl, tmp_path, "--set", key)
    assert_same(changed, sim_comp)
    assert changed["positive"]["f_c"] != base["positive"]["f_c"]
    assert changed["positive"]["f_c"] != 220.0
    assert changed["positive"]["f_c"] == pytest.approx(220.0, rel=0.1)
    # A given compensator file is used as it is, whatever the plant.
    assert_same(base, used_by_sim(ehctl, tmp_path, "--set", key,
                                  "--compensator", tmp_path / "base.yaml"))


def test_identify_rig_needs_a_known_rig(ehctl):
    r = ehctl("identify", "rig", "nope", "--out", "x.yaml")
    assert r.returncode == 2
    assert "rig 'nope'" in r.stderr and "ehb, ehs" in r.stderr
