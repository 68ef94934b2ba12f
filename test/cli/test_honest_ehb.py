"""No plant truth reaches the EHB compensator: `ehctl sim` uses, field by field, what
`ehctl identify rig ehb` writes for the same plant, and a true-friction parameter moves
the compensator only through that identification. Also `--seeds` seed statistics."""
import json
import math

import pytest
import yaml


def compensator_file(path):
    with open(path, encoding="utf-8") as f:
        return yaml.safe_load(f)["controller"]["compensator"]


def sim_json(ehctl, *args):
    r = ehctl("sim", *args, "--json", "-")
    assert r.returncode == 0, r.stderr
    return json.JSONDecoder().raw_decode(r.stdout)[0]


def identify(ehctl, out, *sets):
    r = ehctl("identify", "rig", "ehb", "--out", out, *sets)
    assert r.returncode == 0, r.stderr
    return compensator_file(out)


def used(summary):
    c = summary["compensator"]
    return {b: c[b] for b in ("positive", "negative")}


def test_sim_uses_exactly_the_rig_identification(ehctl, tmp_path):
    written = identify(ehctl, tmp_path / "comp.yaml")
    # without --compensator: identified first (or read from the cache), same values
    s = sim_json(ehctl, "ehb-pedal")
    assert "identified on the rig" in s["compensator"]["source"]
    assert used(s) == written  # every field, exactly (the YAML holds round-trip digits)
    # with --compensator: the file, and the same run
    s2 = sim_json(ehctl, "ehb-pedal", "--compensator", "comp.yaml")
    assert s2["compensator"]["source"] == "file comp.yaml"
    assert used(s2) == written and s2["metrics"] == s["metrics"]
    # the identified lines have the four lines' shape: falling (or flat) to the minimum,
    # rising (or flat) after it
    for b in written.values():
        assert b["f_zero"] >= b["f_min"] > 0 and b["f_max"] >= b["f_min"]
        assert 0 < b["v_min"] < b["v_max"]


def test_true_friction_reaches_the_compensator_only_through_identification(ehctl, tmp_path):
    base = identify(ehctl, tmp_path / "base.yaml")
    key = "plant.friction.loaded_lugre.positive.f_c=0.040"
    changed = identify(ehctl, tmp_path / "changed.yaml", "--set", key)
    # the rig sees the higher Coulomb level, on the positive branch only
    assert changed["positive"]["f_min"] > base["positive"]["f_min"] + 0.005
    assert changed["negative"] == pytest.approx(base["negative"], rel=0.02)
    assert used(sim_json(ehctl, "ehb-pedal", "--set", key)) == changed
    # with a given file the truth changes nothing in the compensator
    assert used(sim_json(ehctl, "ehb-pedal", "--set", key, "--compensator", "base.yaml")) == base
    # a term the vented rig cannot see (the return stroke's load friction) leaves the
    # identification, and so the compensator, as it was
    hidden = "plant.friction.loaded_lugre.load.negative=5e-8"
    assert identify(ehctl, tmp_path / "hidden.yaml", "--set", hidden) == base
    assert used(sim_json(ehctl, "ehb-pedal", "--set", hidden)) == base
    # plant.friction.scale is the plant's drift after identification: compensator as before
    assert used(sim_json(ehctl, "ehb-pedal", "--set", "plant.friction.scale=2")) == base


def test_seeds_give_mean_and_standard_error_of_separate_runs(ehctl, tmp_path):
    runs = [sim_json(ehctl, "ehb-step", "--seed", str(k))["metrics"] for k in (1, 2, 3)]
    s = sim_json(ehctl, "ehb-step", "--seeds", "1-3")
    assert s["seeds"] == {"first": 1, "last": 3, "count": 3}
    for key in ("rmse_mpa", "rmse_measured_mpa", "rmse_settled_measured_mpa", "time_to_target_s"):
        x = [r[key] for r in runs]
        mean = sum(x) / 3
        se = math.sqrt(sum((v - mean) ** 2 for v in x) / 2 / 3)
        got = s["metrics"][key]
        assert got["n"] == 3
        assert got["mean"] == pytest.approx(mean, rel=1e-12)
        assert got["se"] == pytest.approx(se, rel=1e-9, abs=1e-15)


def test_measured_and_settled_keys_beside_the_old_ones(ehctl):
    m = sim_json(ehctl, "ehb-step")["metrics"]
    assert m["rmse_settled_mpa"] == m["rmse_mpa"]
    assert m["rmse_measured_mpa"] == m["rmse_settled_measured_mpa"]
    # 10 kPa of sensor noise on top of the true error
    assert m["rmse_measured_mpa"] > m["rmse_mpa"]
    p = sim_json(ehctl, "ehb-pedal")["metrics"]
    assert p["rmse_settled_mpa"] is None and p["rmse_measured_mpa"] > 0


@pytest.mark.parametrize("args, code, needle", [
    (("identify", "rig", "nope", "--out", "x.yaml"), 2, "rig 'nope'"),
    (("identify", "rig", "ehb"), 2, "needs --out"),
    (("identify", "rig", "ehb", "--out", "x.yaml", "--set", "identification.v_max=5"), 2,
     "identification.v_max"),
    (("sim", "ehb-pedal", "--compensator", "missing.yaml"), 2, "missing.yaml"),
    (("sim", "ehb-pedal", "--seeds", "3-1"), 2, "--seeds"),
    (("sim", "ehs-sine", "--compensator", "x.yaml"), 2, "x.yaml: cannot open compensator file"),
])
def test_bad_input(ehctl, args, code, needle):
    r = ehctl(*args)
    assert r.returncode == code, r.stderr
    assert needle in r.stderr


@pytest.mark.parametrize("args", [("--seeds", "3-1"), ("--seeds", "1-2", "--csv", "t.csv")])
def test_a_usage_error_is_reported_before_the_rig_is_identified(ehctl, tmp_path, monkeypatch, args):
    # with an empty cache, `sim` identifies the compensator first (seconds; minutes in a
    # sanitizer build): a bad --seeds must not wait for it, nor leave a cache entry
    cache = tmp_path / "cache"
    cache.mkdir()
    monkeypatch.setenv("EHCTL_CACHE_DIR", str(cache))
    r = ehctl("sim", "ehb-pedal", *args)
    assert r.returncode == 2 and ("--seeds" in r.stderr or "--csv" in r.stderr), r.stderr
    assert list(cache.iterdir()) == []


def test_a_compensator_file_with_a_missing_key_is_refused(ehctl, tmp_path):
    identify(ehctl, tmp_path / "comp.yaml")
    text = (tmp_path / "comp.yaml").read_text(encoding="utf-8")
    lines = text.splitlines()
    # drop the negative branch's f_max line
    neg = next(i for i, l in enumerate(lines) if l.strip().startswith("negative:"))
    drop = next(i for i in range(neg, len(lines)) if lines[i].strip().startswith("f_max:"))
    (tmp_path / "cut.yaml").write_text("\n".join(lines[:drop] + lines[drop + 1:]) + "\n")
    r = ehctl("sim", "ehb-pedal", "--compensator", "cut.yaml")
    assert r.returncode == 2, r.stderr
    assert "controller.compensator.negative.f_max" in r.stderr



def cache_values(entry):
    """{branch: {name: value}} of an identification cache file (after its comment line)."""
    values = {}
    for line in entry.read_text(encoding="utf-8").splitlines()[1:]:
        key, value = line.split(": ")
        branch, name = key.split(".")
        values.setdefault(branch, {})[name] = float(value)
    return values


def test_the_identification_cache_gives_the_identified_values_and_survives_damage(
        ehctl, tmp_path, monkeypatch):
    """The cache file is the rig result to the last bit (a plain list of the ten values),
    and a file it cannot read (damaged, or another format) is identified again and
    overwritten, with the same result."""
    cache = tmp_path / "cache"
    monkeypatch.setenv("EHCTL_CACHE_DIR", str(cache))
    written = identify(ehctl, tmp_path / "comp.yaml")
    first = sim_json(ehctl, "ehb-step")  # identifies, writes the cache
    (entry,) = cache.glob("ehb-compensator-*.yaml")
    assert first["compensator"]["source"] == f"identified on the rig (cached: {entry})"
    assert cache_values(entry) == written == used(first)
    cached = sim_json(ehctl, "ehb-step")  # reads it
    assert used(cached) == written and cached["metrics"] == first["metrics"]
    for damage in ("positive.f_zero: 0.5\n", (tmp_path / "comp.yaml").read_text(encoding="utf-8")):
        entry.write_text(damage, encoding="utf-8")
        again = sim_json(ehctl, "ehb-step")  # identified again: the same values, rewritten
        assert used(again) == written and again["metrics"] == first["metrics"]
        assert cache_values(entry) == written
