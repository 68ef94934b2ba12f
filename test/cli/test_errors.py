"""Every class of bad input exits with status 2 and a message naming the file and line
(or the parameter key)."""
import re

import pytest

GOOD_CSV = "t,v\n0,0.01\n0.001,0.02\n0.002,-0.01\n"


def friction(ehctl, *extra, velocity="in.csv", model="lugre"):
    return ehctl("friction", "--model", model, "--velocity", velocity, "--out", "out.csv", *extra)


def assert_bad_input(r, *fragments):
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert r.stderr.startswith("error: ") or "Run with --help" in r.stderr, r.stderr
    for fragment in fragments:
        assert fragment in r.stderr, (fragment, r.stderr)


@pytest.mark.parametrize("content, fragments", [
    # non-numeric cell at line 4, column 7 (1-based characters)
    ("t,v\n0,0.01\n0.001,0.02\n0.002,0.0x3\n", ["in.csv:4:7:", "column 'v'", "'0.0x3' is not a number"]),
    ("t,v\n0,0.01\n0.001,\n", ["in.csv:3:7:", "is not a number"]),
    ("t,v\n0,0.01\n0.001,0.02,7\n", ["in.csv:3:", "expected 2 cells"]),
    ("t,speed\n0,0.01\n", ["in.csv:1:", "missing column 'v'"]),
    ("t,v\n0,0.01\n0.002,0.02\n0.002,0.03\n", ["in.csv:4:1:", "strictly increasing"]),
    ("t,v\n0,0.01\n0.001,0.02\n0.0005,0.03\n", ["in.csv:4:1:", "strictly increasing"]),
    ("t,v\n0,0.01\n0.001,nan\n", ["in.csv:3:7:", "not finite"]),
    ("t,v\n0,0.01\ninf,0.02\n", ["in.csv:3:1:", "not finite"]),
    ("", ["in.csv", "empty file"]),
    ("t,v\n", ["in.csv:1:", "no data rows"]),
])
def test_malformed_velocity_csv(ehctl, tmp_path, content, fragments):
    (tmp_path / "in.csv").write_text(content)
    assert_bad_input(friction(ehctl), *fragments)
    assert not (tmp_path / "out.csv").exists()


def test_unknown_model_lists_valid_ones(ehctl, tmp_path):
    (tmp_path / "in.csv").write_text(GOOD_CSV)
    r = friction(ehctl, model="stribeck")
    assert_bad_input(r, "unknown model 'stribeck'")
    for name in ("coulomb-viscous", "tustin", "four-line", "lugre", "lugre-steady"):
        assert name in r.stderr


def test_missing_files(ehctl, tmp_path):
    assert_bad_input(friction(ehctl, velocity="nope.csv"), "nope.csv", "cannot open")
    (tmp_path / "in.csv").write_text(GOOD_CSV)
    assert_bad_input(friction(ehctl, "--params", "nope.yaml"), "nope.yaml", "cannot open")
    assert_bad_input(ehctl("identify", "lugre-steady", "--data", "nope.csv"), "nope.csv")


@pytest.mark.parametrize("yaml_text, fragments", [
    ("friction:\n  lugre:\n    positive:\n      f_x: 1\n",
     ["p.yaml:4:7:", "friction.lugre.positive.f_x", "unknown key 'f_x'", "f_c, f_s"]),
    ("friction:\n  lugre:\n    positive: {f_c: 170}\n  stribeck: {}\n",
     ["p.yaml:4:3:", "friction.stribeck", "unknown key"]),
    ("plant:\n  x: 1\n", ["p.yaml:1:1:", "unknown key 'plant'"]),
    ("friction:\n  lugre:\n    negative:\n      f_s: big\n",
     ["p.yaml:4:12:", "friction.lugre.negative.f_s", "'big' is not a number"]),
    ("friction:\n  lugre:\n    negative:\n      f_s: [1, 2]\n",
     ["p.yaml:4:12:", "friction.lugre.negative.f_s", "expected a number"]),
    ("friction:\n  lugre: 5\n", ["p.yaml:2:10:", "friction.lugre", "expected a mapping"]),
    ("friction:\n  tustin:\n    shape: cubic\n", ["p.yaml:3:12:", "friction.tustin.shape", "exponential"]),
    ("friction: {lugre: [\n", ["p.yaml:", "YAML syntax error"]),
    # non-physical values: caught by the models' validate(), named by file:line and key
    ("friction:\n  lugre:\n    positive:\n      sigma0: -2.0e6\n",
     ["p.yaml:4:", "friction.lugre.positive.sigma0", "must be > 0"]),
    ("friction:\n  lugre:\n    negative:\n      f_s: 150\n",
     ["p.yaml:4:", "friction.lugre.negative.f_s",
      "must be >= f_c (static friction below Coulomb friction)"]),
    ("friction:\n  lugre:\n    positive:\n      v_s: 0\n",
     ["p.yaml:4:", "friction.lugre.positive.v_s", "must be > 0"]),
    ("friction:\n  tustin:\n    negative:\n      f_c: -1\n",
     ["p.yaml:4:", "friction.tustin.negative.f_c", "must be >= 0"]),
    ("friction:\n  four_line:\n    positive:\n      v_max: 0.01\n",
     ["p.yaml:4:", "friction.four_line.positive.v_max", "must be > v_min"]),
    ("friction:\n  lugre:\n    positive:\n      f_c: .nan\n",
     ["p.yaml:4:", "friction.lugre.positive.f_c", "finite"]),
    # g(v) tends to f_c at speed and must stay > 0 (f_c = 0 gave F = -1e58 N, exit 0)
    ("friction:\n  lugre:\n    positive:\n      f_c: 0\n",
     ["p.yaml:4:", "friction.lugre.positive.f_c", "must be > 0"]),
    ("friction:\n  lugre:\n    negative:\n      f_c: 0.1\n",
     ["p.yaml:4:", "friction.lugre.negative.f_c", "must be >= f_s/1000"]),
])
def test_bad_parameter_file(ehctl, tmp_path, yaml_text, fragments):
    (tmp_path / "p.yaml").write_text(yaml_text)
    assert_bad_input(ehctl("params", "friction", "--params", "p.yaml"), *fragments)
    (tmp_path / "in.csv").write_text(GOOD_CSV)
    assert_bad_input(friction(ehctl, "--params", "p.yaml"), *fragments)


@pytest.mark.parametrize("assignment, fragments", [
    ("friction.lugre.positive.f_c=nan", ["friction.lugre.positive.f_c", "must be finite"]),
    ("friction.lugre.positive.sigma0=-1", ["friction.lugre.positive.sigma0", "must be > 0"]),
    ("friction.lugre.positive.f_s=100", ["friction.lugre.positive.f_s", "must be >= f_c"]),
    ("friction.lugre.negative.v_s=0", ["friction.lugre.negative.v_s", "must be > 0"]),
    ("friction.lugre.positive.f_c=0", ["friction.lugre.positive.f_c", "must be > 0"]),
    ("friction.lugre.negative.f_c=1e-3", ["friction.lugre.negative.f_c", "must be >= f_s/1000"]),
    ("friction.lugre.positive.fc=1", ["unknown key 'friction.lugre.positive.fc'", "f_c, f_s"]),
    ("friction.lugre=1", ["friction.lugre", "is a section"]),
    ("friction.lugre.positive.f_c", ["expected dotted.key=value"]),
    ("friction.lugre.positive.f_c=1O0", ["friction.lugre.positive.f_c", "'1O0' is not a number"]),
])
def test_bad_set(ehctl, tmp_path, assignment, fragments):
    (tmp_path / "in.csv").write_text(GOOD_CSV)
    r = friction(ehctl, "--set", assignment)
    assert_bad_input(r, "--set", *fragments)


def test_usage_errors_exit_2(ehctl, tmp_path):
    (tmp_path / "in.csv").write_text(GOOD_CSV)
    assert_bad_input(ehctl("friction", "--velocity", "in.csv", "--out", "o.csv"), "--model")
    assert_bad_input(ehctl("frobnicate"))
    assert_bad_input(ehctl())
    assert_bad_input(ehctl("params"))
    assert_bad_input(ehctl("identify", "lugre-static", "--data", "in.csv"), "lugre-static")


@pytest.mark.parametrize("method, content, fragments", [
    ("lugre-steady", "v,force\n0.01,200\n", ["in.csv:1:", "missing column 'F'"]),
    ("four-line", "v,F\n0.01,200\n-0.01,abc\n", ["in.csv:3:7:", "not a number"]),
    ("lugre-dynamic", "t,v,F\n0,0,0\n", ["in.csv:1:", "missing column 'run'"]),
    ("lugre-dynamic", "run,t,v,F\n1.5,0,0,0\n", ["in.csv:2:1:", "whole number"]),
    ("lugre-dynamic", "run,t,v,F\n1,0,0,0\n1,0,0.1,0\n", ["in.csv:3:", "strictly increasing"]),
])
def test_bad_identify_data(ehctl, tmp_path, method, content, fragments):
    (tmp_path / "in.csv").write_text(content)
    assert_bad_input(ehctl("identify", method, "--data", "in.csv"), *fragments)


def test_unusable_fit_data_is_bad_input(ehctl, tmp_path):
    # only positive speeds: the negative branch cannot be fitted
    (tmp_path / "in.csv").write_text("v,F\n" + "".join(f"{v},{200 + v}\n" for v in (0.01, 0.02, 0.03)))
    r = ehctl("identify", "four-line", "--data", "in.csv")
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert re.search(r"in\.csv: identify four-line: \S+", r.stderr), r.stderr


# ---- issue 13: parameter inputs that were accepted as nonsense -------------------------

@pytest.mark.parametrize("yaml_text, fragments", [
    # duplicate keys and sections: the last one silently won
    ("friction:\n  lugre:\n    positive:\n      f_c: 100\n      f_c: 120\n",
     ["p.yaml:5:", "friction.lugre.positive.f_c", "given twice", "p.yaml:4"]),
    ("friction:\n  tustin:\n    shape: gaussian\nfriction:\n  lugre: {}\n",
     ["p.yaml:4:", "friction", "given twice"]),
])
def test_duplicate_keys_are_errors(ehctl, tmp_path, yaml_text, fragments):
    (tmp_path / "p.yaml").write_text(yaml_text)
    assert_bad_input(ehctl("params", "friction", "--params", "p.yaml"), *fragments)


def test_a_directory_as_params_is_an_error(ehctl, tmp_path):
    (tmp_path / "d").mkdir()
    assert_bad_input(ehctl("params", "friction", "--params", "d"), "d", "is a directory")


@pytest.mark.parametrize("assignment, fragments", [
    # float-to-int conversion of 1e12 was undefined behaviour
    ("plant.substeps=1e12", ["plant.substeps", "'1e12' is not an integer"]),
    ("plant.substeps=99999999999", ["plant.substeps", "out of range for an integer"]),
    ("sensors.encoder_counts_per_rev=4096.5", ["sensors.encoder_counts_per_rev", "not an integer"]),
    ("sensors.pressure_bits=1e3", ["sensors.pressure_bits", "not an integer"]),
    # a tick's work and the encoder word stay bounded (2e9 sub-steps ran for hours)
    ("plant.substeps=2000000000", ["--set plant.substeps=2000000000", "plant.substeps",
                                   "must be in [1, 100000]"]),
    ("sensors.encoder_counts_per_rev=33554432", ["sensors.encoder_counts_per_rev",
                                                 "must be in [1, 2^24]"]),
    ("sensors.pressure_bits=40", ["--set sensors.pressure_bits=40", "sensors.pressure_bits"]),
    # the rig identification's speeds are v_max/5 mm/s runs: bounded
    ("identification.v_max=1000", ["--set identification.v_max=1000",
                                   "identification.v_max", "must be in"]),
    ("controller.prefill=2", ["controller.prefill", "not true or false"]),
    # a pedal gain's error used to be named after the active-braking one
    ("controller.pedal.lambda=0", ["--set controller.pedal.lambda=0: controller.pedal.lambda"]),
])
def test_bad_ehb_set_names_the_key_and_where_it_came_from(ehctl, assignment, fragments):
    assert_bad_input(ehctl("sim", "ehb-rect", "--set", assignment, "--json", "-"), *fragments)


def test_ehs_substeps_are_bounded(ehctl):
    assert_bad_input(ehctl("sim", "ehs-sine", "--set", "plant.substeps=2000000000", "--json", "-"),
                     "plant.substeps", "must be in [1, 100000]")


@pytest.mark.parametrize("key", ["plant.friction.positive.f_c", "controller.compensator.negative.f_c"])
def test_ehs_lugre_without_coulomb_level_is_rejected(ehctl, key):
    assert_bad_input(ehctl("sim", "ehs-sine", "--set", f"{key}=0", "--json", "-"),
                     f"--set {key}=0", key, "must be > 0")


@pytest.mark.parametrize("command", [("sim", "ehb-rect", "--json", "-"),
                                     ("reproduce", "ehb", "--out", "unused"),
                                     ("hil", "--scenario", "ehb-pedal")])
def test_negative_seed_is_an_error(ehctl, command):
    # CLI11 read -1 as 2^64 - 1 (hil passed it on to its nodes so)
    assert_bad_input(ehctl(*command, "--seed", "-1"), "--seed", "must be a whole number")



@pytest.mark.parametrize("command", [("identify", "rig", "ehs", "--out", "c.txt"),
                                     ("sim", "ehs-square", "--json", "-")])
def test_ehs_rig_identification_without_pressure_noise(ehctl, command):
    # every constant-velocity run counted as a limit cycle against a zero noise floor:
    # exit 1, "steady-state fit failed: n: must be > 0 (no samples)", after 170 runs
    assert_bad_input(ehctl(*command, "--set", "sensors.pressure_noise=0"),
                     "sensors.pressure_noise = 0", "--compensator")
