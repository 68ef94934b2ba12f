"""ehctl params: the default parameter file, its comments, and --params/--set round trips."""
import re

import yaml

# paper B Table 2, magnitudes per direction
TABLE2 = {
    "positive": dict(f_c=163.152, f_s=456.037, v_s=0.00756, sigma0=2e6, sigma1=1000, sigma2=175.202),
    "negative": dict(f_c=194.730, f_s=372.657, v_s=0.00966, sigma0=6e5, sigma1=1000, sigma2=145.923),
}


def leaves(tree, prefix=""):
    for key, value in tree.items():
        path = f"{prefix}.{key}" if prefix else key
        if isinstance(value, dict):
            yield from leaves(value, path)
        else:
            yield path, value


def test_defaults_parse_as_yaml_with_table2_values(ehctl):
    r = ehctl("params", "friction")
    assert r.returncode == 0, r.stderr
    doc = yaml.safe_load(r.stdout)
    assert set(doc) == {"friction"}
    assert set(doc["friction"]) == {"coulomb_viscous", "tustin", "four_line", "lugre"}
    for branch, values in TABLE2.items():
        lugre = doc["friction"]["lugre"][branch]
        assert set(lugre) == set(values)
        for key, value in values.items():
            assert float(lugre[key]) == value, (branch, key)
        cv = doc["friction"]["coulomb_viscous"][branch]
        assert float(cv["f_c"]) == values["f_c"] and float(cv["f_v"]) == values["sigma2"]
    assert doc["friction"]["tustin"]["shape"] == "exponential"
    for path, value in leaves(doc):
        if not path.endswith("shape"):
            assert isinstance(value, (int, float)), (path, value)


def test_every_leaf_has_a_unit_comment(ehctl):
    text = ehctl("params", "friction").stdout
    leaf_lines = [line for line in text.splitlines()
                  if not line.lstrip().startswith("#") and re.match(r"^\s*\w+:\s*[^\s#]", line)]
    assert len(leaf_lines) == 2 * 2 + 1 + 2 * 4 + 2 * 5 + 2 * 6
    for line in leaf_lines:
        assert "#" in line, line
        comment = line.split("#", 1)[1]
        assert re.search(r"\[[^\]]+\]", comment), f"no [unit] in: {line}"
    # the magnitudes-and-sign convention is stated
    assert "magnitude" in text and "sign" in text


def test_round_trip_through_params_file(ehctl, tmp_path):
    first = ehctl("params", "friction")
    (tmp_path / "p.yaml").write_text(first.stdout, encoding="utf-8")
    second = ehctl("params", "friction", "--params", "p.yaml")
    assert second.returncode == 0, second.stderr
    assert second.stdout == first.stdout


def test_out_file_equals_stdout(ehctl, tmp_path):
    stdout = ehctl("params", "friction").stdout
    r = ehctl("params", "friction", "--out", "out.yaml")
    assert r.returncode == 0 and r.stdout == ""
    assert (tmp_path / "out.yaml").read_text(encoding="utf-8") == stdout


def test_subset_file_and_set_override(ehctl, tmp_path):
    (tmp_path / "p.yaml").write_text(
        "friction:\n  lugre:\n    positive: {f_c: 170, sigma0: 1.5e6}\n  tustin:\n    shape: gaussian\n",
        encoding="utf-8")
    r = ehctl("params", "friction", "--params", "p.yaml",
              "--set", "friction.lugre.positive.f_c=171.5",
              "--set", "friction.coulomb_viscous.negative.f_v=100")
    assert r.returncode == 0, r.stderr
    doc = yaml.safe_load(r.stdout)["friction"]
    assert float(doc["lugre"]["positive"]["f_c"]) == 171.5      # --set after the file
    assert float(doc["lugre"]["positive"]["sigma0"]) == 1.5e6   # from the file
    assert float(doc["lugre"]["positive"]["f_s"]) == 456.037    # default kept
    assert doc["tustin"]["shape"] == "gaussian"
    assert float(doc["coulomb_viscous"]["negative"]["f_v"]) == 100


def test_full_precision_values_round_trip(ehctl, tmp_path):
    value = 0.1 + 0.2  # 0.30000000000000004 needs 17 digits
    r = ehctl("params", "friction", "--set", f"friction.lugre.positive.v_s={value!r}")
    doc = yaml.safe_load(r.stdout)
    assert float(doc["friction"]["lugre"]["positive"]["v_s"]) == value


def test_unknown_set_names_the_available_ones(ehctl):
    r = ehctl("params", "nonsense")
    assert "available: friction, ehb, ehs" in r.stderr
    assert r.returncode == 2 and "nonsense" in r.stderr


def test_version_and_help(ehctl):
    r = ehctl("--version")
    assert r.returncode == 0 and re.fullmatch(r"\d+\.\d+\.\d+\s*", r.stdout)
    r = ehctl("--help")
    assert r.returncode == 0
    for word in ("params", "friction", "identify", "Exit status", "--set"):
        assert word in r.stdout
    for command in ("params", "friction", "identify"):
        r = ehctl(command, "--help")
        assert r.returncode == 0 and "--params" in r.stdout, command
    assert "run,t,v,F" in ehctl("identify", "--help").stdout
