"""ehctl fuzzy: MATLAB .fis evaluation against hand-computed centroids and an independent
numpy Mamdani, and every class of malformed .fis file → exit 2 naming file:line."""
import pathlib
import re

import numpy as np
import pytest

from conftest import REPO, read_csv, write_csv

EXAMPLES = REPO / "examples" / "fis"


def run_fuzzy(ehctl, tmp_path, fis, header, rows):
    write_csv(tmp_path / "in.csv", header, rows)
    r = ehctl("fuzzy", "--fis", fis, "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 0, r.stderr
    return read_csv(tmp_path / "out.csv")


def test_two_rule_system_by_hand(ehctl, tmp_path):
    x = [0, 2, 5, 10, 3.5, 6.5, -5, 14]
    header, out = run_fuzzy(ehctl, tmp_path, EXAMPLES / "two_rule.fis", ["x"], [[v] for v in x])
    assert header == ["x", "y"]
    # x <= 2: only 'low' fires at 1 → the whole triangle [0 0 1]: centroid 1/3 (and
    # clamped inputs behave as the range edge). x >= 8: 2/3. x = 5: both at 0.5 →
    # symmetric → 1/2. x = 3.5: low 0.75, high 0.25: μ = 0.75 on [0, .25], 1 − y on
    # [.25, .75], 0.25 on [.75, 1]: area 1/2, moment 37/192 → 37/96; mirror at 6.5.
    expected = [1 / 3, 1 / 3, 0.5, 2 / 3, 37 / 96, 1 - 37 / 96, 1 / 3, 2 / 3]
    np.testing.assert_allclose(out[:, 0], x)
    np.testing.assert_allclose(out[:, 1], expected, rtol=0, atol=1e-14)


def test_output_keeps_the_input_columns_as_read(ehctl, tmp_path):
    (tmp_path / "in.csv").write_text("t,x,note\n0,2.50,7\n1,1e1,8\n")
    r = ehctl("fuzzy", "--fis", EXAMPLES / "two_rule.fis", "--inputs", "in.csv", "--out", "-")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "t,x,note,y"
    assert lines[1].startswith("0,2.50,7,")
    assert lines[2].startswith("1,1e1,8,")


def trimf(x, a, b, c):
    left = (x - a) / (b - a) if b > a else (x >= a) * 1.0
    right = (c - x) / (c - b) if c > b else (x <= c) * 1.0
    return np.maximum(0.0, np.minimum(left, right))


def parse_mfs(path):
    """(inputs, output) as lists of [a b c] from the example file, via a regex of its own."""
    text = pathlib.Path(path).read_text()
    sections = re.split(r"^\[(\w+)\]\s*$", text, flags=re.M)
    blocks = dict(zip(sections[1::2], sections[2::2]))

    def mfs(block):
        return [list(map(float, m.split())) for m in re.findall(r"'trimf',\[([^\]]*)\]", block)]

    rules = [tuple(int(v) for v in re.match(r"(\d+) (\d+), (\d+)", line).groups())
             for line in blocks["Rules"].strip().splitlines()]
    rng = list(map(float, re.search(r"Range=\[([^\]]*)\]", blocks["Output1"]).group(1).split()))
    return mfs(blocks["Input1"]), mfs(blocks["Input2"]), mfs(blocks["Output1"]), rules, rng


def test_pd_table_against_dense_numpy_integration(ehctl, tmp_path):
    in1, in2, outs, rules, (lo, hi) = parse_mfs(EXAMPLES / "pd_7x7.fis")
    assert len(rules) == 49
    rng = np.random.default_rng(3)
    e = rng.uniform(-1.1, 1.1, 25)
    de = rng.uniform(-1.1, 1.1, 25)
    header, out = run_fuzzy(ehctl, tmp_path, EXAMPLES / "pd_7x7.fis", ["error", "error_rate"],
                            zip(e, de))
    assert header == ["error", "error_rate", "command"]
    y = np.linspace(lo, hi, 1_000_001)
    for k in range(len(e)):
        x1, x2 = np.clip(e[k], -1, 1), np.clip(de[k], -1, 1)
        alpha = np.zeros(7)
        for i, j, o in rules:
            alpha[o - 1] = max(alpha[o - 1], min(trimf(x1, *in1[i - 1]), trimf(x2, *in2[j - 1])))
        mu = np.max([np.minimum(alpha[m], trimf(y, *outs[m])) for m in range(7)], axis=0)
        centroid = np.trapezoid(y * mu, y) / np.trapezoid(mu, y)
        assert out[k, 2] == pytest.approx(centroid, abs=1e-8), (e[k], de[k])


NOT_OR_FIS = """[System]
Name='logic'
Type='mamdani'
NumInputs=2
NumOutputs=1
NumRules=2
AndMethod='prod'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='a'
Range=[0 1]
NumMFs=1
MF1='hi':'trimf',[0 1 1]

[Input2]
Name='b'
Range=[0 1]
NumMFs=1
MF1='hi':'trimf',[0 1 1]

[Output1]
Name='y'
Range=[0 3]
NumMFs=2
MF1='left':'trapmf',[0 0 1 1]
MF2='right':'trapmf',[2 2 3 3]

[Rules]
-1 0, 1 (1) : 1
1 1, 2 (0.5) : 2
"""


def test_not_dont_care_or_and_weight(ehctl, tmp_path):
    (tmp_path / "logic.fis").write_text(NOT_OR_FIS)
    # a = 0.25, b = 0.5: rule 1 NOT a = 0.75 (b don't care) → 'left' [0,1] clipped at 0.75;
    # rule 2 max(0.25, 0.5)·0.5 = 0.25 → 'right' [2,3] clipped at 0.25. Rectangles:
    # centroid = (0.75·0.5 + 0.25·2.5)/(0.75 + 0.25) = 1.0.
    _, out = run_fuzzy(ehctl, tmp_path, tmp_path / "logic.fis", ["a", "b"], [[0.25, 0.5]])
    assert out[0, 2] == pytest.approx(1.0, abs=1e-14)


def test_no_rule_fired_gives_mid_range_and_a_warning(ehctl, tmp_path):
    (tmp_path / "logic.fis").write_text(NOT_OR_FIS)
    write_csv(tmp_path / "in.csv", ["a", "b"], [[1.0, 0.0]])  # NOT a = 0: rule 1 does not fire
    fis = tmp_path / "one.fis"
    fis.write_text(NOT_OR_FIS.replace("NumRules=2", "NumRules=1").replace("1 1, 2 (0.5) : 2\n", ""))
    r = ehctl("fuzzy", "--fis", fis, "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 0, r.stderr
    assert "no rule fired for output 'y' in 1 of 1 rows" in r.stderr
    _, out = read_csv(tmp_path / "out.csv")
    assert out[0, 2] == 1.5


GOOD = (EXAMPLES / "two_rule.fis").read_text()


def mutate(old, new):
    assert old in GOOD
    return GOOD.replace(old, new, 1)


MALFORMED = [
    # (name, file text, fragments expected in stderr: "bad.fis:LINE:" and the message)
    ("missing [System]", GOOD[GOOD.index("[Input1]"):], ["missing section [System]"]),
    ("missing [Output1]", GOOD[:GOOD.index("[Output1]")] + GOOD[GOOD.index("[Rules]"):],
     ["bad.fis:6:", "missing section [Output1]", "NumOutputs=1"]),
    ("missing [Rules]", GOOD[:GOOD.index("[Rules]")], ["bad.fis:7:", "missing section [Rules]"]),
    ("unknown MF type", mutate("'trapmf',[0 0 2 8]", "'rampmf',[1 0]"),
     ["bad.fis:18:", "unknown membership function type 'rampmf'", "trimf, trapmf, linsmf"]),
    ("MF index overflowing an int", mutate("MF2='high'", "MF99999999999='high'"),
     ["bad.fis:19:", "MF99999999999: membership function index too large"]),
    ("gaussmf sigma 0", mutate("'trapmf',[0 0 2 8]", "'gaussmf',[0 5]"),
     ["bad.fis:18:", "gaussmf sigma must be > 0"]),
    ("gbellmf parameter count", mutate("'trapmf',[0 0 2 8]", "'gbellmf',[1 2]"),
     ["bad.fis:18:", "gbellmf takes 3 parameters, got 2"]),
    ("gbellmf non-zero padding", mutate("'trapmf',[0 0 2 8]", "'gbellmf',[1 2 3 4]"),
     ["bad.fis:18:", "gbellmf takes 3 parameters, got 4", "zero padding"]),
    ("gbellmf b <= 0", mutate("'trapmf',[0 0 2 8]", "'gbellmf',[1 -2 3]"),
     ["bad.fis:18:", "gbellmf b must be > 0"]),
    ("sigmf not a number", mutate("'trapmf',[0 0 2 8]", "'sigmf',[1 x]"),
     ["bad.fis:18:", "'x' is not a number"]),
    ("linsmf reversed", mutate("'trapmf',[0 0 2 8]", "'linsmf',[5 1]"),
     ["bad.fis:18:", "linsmf/linzmf need a <= b"]),
    ("Sugeno output with a Mamdani MF", mutate("Type='mamdani'", "Type='sugeno'").replace(
        "DefuzzMethod='centroid'", "DefuzzMethod='wtaver'"),
     ["bad.fis:25:", "'trimf' is not a Sugeno output function"]),
    ("Sugeno linear arity", mutate("Type='mamdani'", "Type='sugeno'").replace(
        "DefuzzMethod='centroid'", "DefuzzMethod='wtaver'").replace(
        "'small':'trimf',[0 0 1]", "'small':'linear',[1 2 3]"),
     ["bad.fis:25:", "linear takes 2 parameters (one per input, then the constant), got 3"]),
    ("Sugeno with a Mamdani method", mutate("Type='mamdani'", "Type='sugeno'"),
     ["bad.fis:12:", "DefuzzMethod='centroid' is not supported", "'wtaver', 'wtsum'"]),
    ("hybrid", mutate("Type='mamdani'", "Type='hybrid'"),
     ["bad.fis:3:", "Type='hybrid' is not supported", "Mamdani and Sugeno"]),
    ("NumRules huge", mutate("NumRules=2", "NumRules=200000"), ["bad.fis:7:", "NumRules must be <="]),
    ("MF parameter count", mutate("'trimf',[0 0 1]", "'trimf',[0 0 0.5 1]"),
     ["bad.fis:25:", "trimf takes 3 parameters, got 4"]),
    ("MF parameters out of order", mutate("'trimf',[0 0 1]", "'trimf',[0 1 0.5]"),
     ["bad.fis:25:", "non-decreasing"]),
    ("rule arity (antecedents)", mutate("1, 1 (1) : 1", "1 1, 1 (1) : 1"),
     ["bad.fis:29:", "2 antecedents, the system has 1 inputs"]),
    ("rule arity (consequents)", mutate("2, 2 (1) : 1", "2, 2 1 (1) : 1"),
     ["bad.fis:30:", "2 consequents, the system has 1 outputs"]),
    ("rule syntax", mutate("2, 2 (1) : 1", "2 2 1 1"), ["bad.fis:30:", "expected a rule like"]),
    ("rule MF index", mutate("2, 2 (1) : 1", "3, 2 (1) : 1"),
     ["bad.fis:30:", "input 'x' has 2 membership functions"]),
    ("rule weight", mutate("2, 2 (1) : 1", "2, 2 (1.5) : 1"), ["bad.fis:30:", "weight"]),
    ("rule connective", mutate("2, 2 (1) : 1", "2, 2 (1) : 3"), ["bad.fis:30:", "1 (AND) or 2 (OR)"]),
    ("negated consequent", mutate("2, 2 (1) : 1", "2, -2 (1) : 1"),
     ["bad.fis:30:", "negated consequents"]),
    ("NumRules mismatch", mutate("NumRules=2", "NumRules=3"), ["bad.fis:7:", "NumRules=3", "has 2"]),
    ("range reversed", mutate("Range=[0 10]", "Range=[10 0]"),
     ["bad.fis:16:", "Range=[10 0] is reversed"]),
    ("range empty", mutate("Range=[0 1]", "Range=[1 1]"), ["bad.fis:23:", "reversed or empty"]),
    ("range arity", mutate("Range=[0 10]", "Range=[0]"), ["bad.fis:16:", "expected [min max]"]),
    ("NumMFs larger", mutate("NumMFs=2\nMF1='low'", "NumMFs=3\nMF1='low'"),
     ["bad.fis:17:", "NumMFs=3 but [Input1] has no MF3="]),
    ("NumMFs smaller", mutate("NumMFs=2\nMF1='low'", "NumMFs=1\nMF1='low'"),
     ["bad.fis:19:", "MF2 but NumMFs=1"]),
    ("unsupported AndMethod", mutate("AndMethod='min'", "AndMethod='mean'"),
     ["bad.fis:8:", "AndMethod='mean' is not supported", "'min', 'prod'"]),
    ("unsupported AggMethod", mutate("AggMethod='max'", "AggMethod='einstein_sum'"),
     ["bad.fis:11:", "AggMethod='einstein_sum' is not supported", "'max', 'sum', 'probor'"]),
    ("unsupported DefuzzMethod", mutate("DefuzzMethod='centroid'", "DefuzzMethod='wtaver'"),
     ["bad.fis:12:", "DefuzzMethod='wtaver' is not supported", "for a Mamdani system"]),
    ("unknown key", mutate("Version=2.0", "Versoin=2.0"), ["bad.fis:4:", "unknown key 'Versoin'"]),
    ("duplicate key", mutate("NumMFs=2\n", "NumMFs=2\nNumMFs=2\n"), ["bad.fis:18:", "duplicate key"]),
    ("unknown section", mutate("[Rules]", "[Rulez]"), ["bad.fis:28:", "unknown section [Rulez]"]),
    ("extra section", GOOD + "\n[Input2]\nName='z'\n", ["bad.fis:32:", "unexpected section [Input2]"]),
    ("not a number", mutate("[0 0 2 8]", "[0 0 two 8]"), ["bad.fis:18:", "'two' is not a number"]),
    ("missing key", mutate("NumInputs=1\n", ""), ["bad.fis:1:", "[System] has no NumInputs="]),
    ("unquoted", mutate("Name='x'", "Name=x"), ["bad.fis:15:", "expected a quoted string"]),
]


@pytest.mark.parametrize("name, text, fragments", MALFORMED, ids=[m[0] for m in MALFORMED])
def test_malformed_fis_exits_2_naming_file_and_line(ehctl, tmp_path, name, text, fragments):
    (tmp_path / "bad.fis").write_text(text)
    write_csv(tmp_path / "in.csv", ["x"], [[1.0]])
    r = ehctl("fuzzy", "--fis", "bad.fis", "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert r.stderr.startswith("error: bad.fis"), r.stderr
    for fragment in fragments:
        assert fragment in r.stderr, (fragment, r.stderr)
    assert not (tmp_path / "out.csv").exists()


def test_bad_inputs_csv(ehctl, tmp_path):
    fis = EXAMPLES / "two_rule.fis"
    (tmp_path / "in.csv").write_text("z\n1\n")
    r = ehctl("fuzzy", "--fis", fis, "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 2 and "in.csv:1:" in r.stderr and "missing column 'x'" in r.stderr
    (tmp_path / "in.csv").write_text("x\n1\nnan\n")
    r = ehctl("fuzzy", "--fis", fis, "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 2 and "in.csv:3:" in r.stderr and "not finite" in r.stderr
    (tmp_path / "in.csv").write_text("x,y\n1,2\n")
    r = ehctl("fuzzy", "--fis", fis, "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 2 and "column 'y' has the name of an output" in r.stderr
    r = ehctl("fuzzy", "--fis", "nope.fis", "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 2 and "nope.fis: cannot open" in r.stderr


def test_huge_or_binary_input_is_refused_quickly(ehctl, tmp_path):
    (tmp_path / "big.fis").write_bytes(b"[System]\n" + b"x" * (70 << 10) + b"\n")
    write_csv(tmp_path / "in.csv", ["x"], [[1.0]])
    r = ehctl("fuzzy", "--fis", "big.fis", "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 2 and "big.fis:2: line longer than" in r.stderr, r.stderr
    r = ehctl("fuzzy", "--fis", "/dev/zero", "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 2 and "NUL byte" in r.stderr, r.stderr


def test_zero_padded_rows_as_matlab_writes_them(ehctl, tmp_path):
    padded = GOOD.replace("'trimf',[0 0 1]", "'trimf',[0 0 1 0]").replace(
        "'trimf',[0 1 1]", "'trimf',[0 1 1 0]")
    (tmp_path / "padded.fis").write_text(padded)
    write_csv(tmp_path / "in.csv", ["x"], [[3.5]])
    r = ehctl("fuzzy", "--fis", "padded.fis", "--inputs", "in.csv", "--out", "out.csv")
    assert r.returncode == 0, r.stderr
    _, out = read_csv(tmp_path / "out.csv")
    assert out[0, 1] == pytest.approx(37 / 96, abs=1e-14)


ROUND_TRIP = sorted((REPO / "test" / "data" / "fis" / "fuzzylite").rglob("*.fis")) + \
    sorted(EXAMPLES.glob("*.fis"))


def test_export_import_export_is_the_identity(ehctl, tmp_path):
    """Every accepted file: export, re-import, export again gives the same text, and the
    re-imported system evaluates to the same numbers bit for bit."""
    accepted = 0
    for path in ROUND_TRIP:
        r = ehctl("fuzzy", "--fis", path, "--export-fis", "a.fis")
        if r.returncode == 2:
            continue
        assert r.returncode == 0, r.stderr
        accepted += 1
        r = ehctl("fuzzy", "--fis", "a.fis", "--export-fis", "b.fis")
        assert r.returncode == 0, r.stderr
        assert (tmp_path / "a.fis").read_text() == (tmp_path / "b.fis").read_text(), path
        text = (tmp_path / "a.fis").read_text()
        names = re.findall(r"\[Input\d+\]\nName='([^']*)'", text)
        ranges = [list(map(float, m.split())) for m in
                  re.findall(r"\[Input\d+\]\nName='[^']*'\nRange=\[([^\]]*)\]", text)]
        rows = [[lo + (hi - lo) * f for lo, hi in ranges] for f in (0.13, 0.5, 0.77)]
        write_csv(tmp_path / "in.csv", names, rows)
        outs = []
        for fis in (path, tmp_path / "a.fis"):
            r = ehctl("fuzzy", "--fis", fis, "--inputs", "in.csv", "--out", "-")
            assert r.returncode == 0, r.stderr
            outs.append(r.stdout)
        assert outs[0] == outs[1], path
    assert accepted >= 50


def test_export_of_the_controllers_rule_bases(ehctl, tmp_path):
    """The friction controller's PD module, built in C++, exported and read back: the
    49 rules of its table and the seven uniform triangles."""
    r = ehctl("fuzzy", "--builtin", "pd-module", "--export-fis", "pd.fis")
    assert r.returncode == 0, r.stderr
    text = (tmp_path / "pd.fis").read_text()
    assert "NumRules=49" in text and text.count("'trimf'") == 21
    rules = re.findall(r"^(\d) (\d), (\d) \(1\) : 1$", text, flags=re.M)
    table = [[0, 0, 0, 0, 1, 2, 3], [0, 0, 0, 1, 2, 3, 4], [0, 0, 1, 2, 3, 4, 5],
             [0, 1, 2, 3, 4, 5, 6], [1, 2, 3, 4, 5, 6, 6], [2, 3, 4, 5, 6, 6, 6],
             [3, 4, 5, 6, 6, 6, 6]]
    assert [(int(a), int(b), int(c)) for a, b, c in rules] == \
        [(i + 1, j + 1, table[i][j] + 1) for i in range(7) for j in range(7)]
    r = ehctl("fuzzy", "--fis", "pd.fis", "--export-fis", "again.fis")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "again.fis").read_text().replace("Name='pd-module'", "") == \
        text.replace("Name='pd-module'", "")
