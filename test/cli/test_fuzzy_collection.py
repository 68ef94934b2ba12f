"""ehctl fuzzy on a collection of real-world .fis files it did not write: the 72 files of
fuzzylite's examples/ (test/data/fis/fuzzylite, see its README). Each file that uses only
MATLAB-standard features must be accepted and agree with an independent reference
written here (numpy, MATLAB's documented formulas, a fine grid with every kink of the
output terms inserted) to 1e-6 of the output range for Mamdani systems and 1e-12 for
Sugeno systems (closed form); every other file must be rejected with exit 2 naming the
line and the non-standard feature."""
import math
import pathlib
import re

import numpy as np
import pytest

from conftest import REPO, read_csv, write_csv

COLLECTION = REPO / "test" / "data" / "fis" / "fuzzylite"
FILES = sorted(COLLECTION.rglob("*.fis"))

STANDARD_MFS = {"trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf",
                "psigmf", "smf", "zmf", "pimf", "linsmf", "linzmf"}
METHODS = {"AndMethod": {"min", "prod"}, "OrMethod": {"max", "probor"},
           "ImpMethod": {"min", "prod"}, "AggMethod": {"max", "sum", "probor"}}
DEFUZZ = {"mamdani": {"centroid", "bisector", "mom", "som", "lom"},
          "sugeno": {"wtaver", "wtsum"}}


def parse(path):
    """The system as plain Python data, with the line of every key (own regex reader)."""
    sections, current = {}, None
    for number, raw in enumerate(path.read_text().splitlines(), 1):
        line = raw.strip()
        if not line or line[0] in "%#":
            continue
        m = re.fullmatch(r"\[(\w+)\]", line)
        if m:
            current = sections.setdefault(m.group(1), {"_rules": []})
            continue
        if current is sections.get("Rules"):
            current["_rules"].append((line, number))
            continue
        key, _, value = line.partition("=")
        if key.strip() in current:
            current.setdefault("_duplicates", []).append((number, key.strip()))
            continue
        current[key.strip()] = (value.strip(), number)
    return sections


def unquote(v):
    return v.strip().strip("'")


def numbers(text):
    """The numbers of '[a b c]', or None when one is not a plain number (e.g. 'pi/4')."""
    try:
        return [float(x) for x in text.strip().strip("[]").replace(",", " ").split()]
    except ValueError:
        return None


def mf_entries(block):
    """[(type, params or None, line)] of a variable's MFk= keys."""
    out = []
    for k in range(1, int(float(block["NumMFs"][0])) + 1):
        if f"MF{k}" not in block:  # e.g. two MF2= lines: a duplicate key, rejected
            continue
        value, line = block[f"MF{k}"]
        m = re.fullmatch(r"'([^']*)'\s*:\s*'([^']*)'\s*,\s*(\[[^\]]*\])", value)
        out.append((m.group(2), numbers(m.group(3)), line))
    return out


def nonstandard(sections):
    """[(line, token)] of every non-standard feature."""
    sys = sections["System"]
    bad = []
    kind = unquote(sys["Type"][0])
    if kind not in DEFUZZ:
        bad.append((sys["Type"][1], kind))
    for key, allowed in METHODS.items():
        if unquote(sys[key][0]) not in allowed:
            bad.append((sys[key][1], unquote(sys[key][0])))
    if kind in DEFUZZ and unquote(sys["DefuzzMethod"][0]) not in DEFUZZ[kind]:
        bad.append((sys["DefuzzMethod"][1], unquote(sys["DefuzzMethod"][0])))
    for name, block in sections.items():
        if not re.fullmatch(r"(Input|Output)\d+", name):
            continue
        sugeno_out = kind == "sugeno" and name.startswith("Output")
        allowed = {"constant", "linear"} if sugeno_out else STANDARD_MFS
        bad += block.get("_duplicates", [])
        for key, entry in block.items():
            if key not in ("_rules", "_duplicates") and key not in ("Name", "Range", "NumMFs") and \
                    not re.fullmatch(r"MF[1-9]\d*", key):
                bad.append((entry[1], key))  # e.g. fuzzylite's Enabled=, LockValueInRange=
        if numbers(block["Range"][0]) is None:
            bad.append((block["Range"][1], block["Range"][0].strip("[]").split()[0]))
        for mf, params, line in mf_entries(block):
            if mf not in allowed:
                bad.append((line, mf))
            elif params is None:
                bad.append((line, "not a number"))
    for text, line in sections["Rules"]["_rules"]:
        if any(float(v) < 0 for v in text.split(",")[1].split("(")[0].split()):
            bad.append((line, "negated"))
    return bad


# ---- MATLAB's membership functions (Fuzzy Logic Toolbox documentation) -------------

def sig(x, a, c):
    return 1.0 / (1.0 + np.exp(-a * (x - c)))


def smf(x, a, b):
    x = np.asarray(x, float)
    if a >= b:
        return (x >= (a + b) / 2) * 1.0
    y = np.where(x <= a, 0.0, 1.0)
    m1 = (x > a) & (x <= (a + b) / 2)
    m2 = (x > (a + b) / 2) & (x < b)
    y = np.where(m1, 2 * ((x - a) / (b - a)) ** 2, y)
    return np.where(m2, 1 - 2 * ((x - b) / (b - a)) ** 2, y)


def zmf(x, a, b):
    if a >= b:
        return (np.asarray(x, float) <= (a + b) / 2) * 1.0
    return 1.0 - smf(x, a, b)


def mf(kind, p, x):
    x = np.asarray(x, float)
    if kind == "trimf":
        a, b, c = p[:3]
        left = np.where(x < b, (x - a) / (b - a), 1.0) if b > a else (x >= a) * 1.0
        right = np.where(x > b, (c - x) / (c - b), 1.0) if c > b else (x <= c) * 1.0
        return np.clip(np.minimum(left, right), 0, 1)
    if kind == "trapmf":
        a, b, c, d = p[:4]
        left = np.where(x < b, (x - a) / (b - a), 1.0) if b > a else (x >= a) * 1.0
        right = np.where(x > c, (d - x) / (d - c), 1.0) if d > c else (x <= d) * 1.0
        return np.clip(np.minimum(left, right), 0, 1)
    if kind == "gaussmf":
        s, c = p[:2]
        return np.exp(-((x - c) ** 2) / (2 * s * s))
    if kind == "gauss2mf":
        s1, c1, s2, c2 = p[:4]
        left = np.where(x <= c1, np.exp(-((x - c1) ** 2) / (2 * s1 * s1)), 1.0)
        right = np.where(x >= c2, np.exp(-((x - c2) ** 2) / (2 * s2 * s2)), 1.0)
        return left * right
    if kind == "gbellmf":
        a, b, c = p[:3]
        return 1.0 / (1.0 + np.abs((x - c) / a) ** (2 * b))
    if kind == "sigmf":
        return sig(x, p[0], p[1])
    if kind == "dsigmf":
        return np.abs(sig(x, p[0], p[1]) - sig(x, p[2], p[3]))
    if kind == "psigmf":
        return sig(x, p[0], p[1]) * sig(x, p[2], p[3])
    if kind == "smf":
        return smf(x, p[0], p[1])
    if kind == "zmf":
        return zmf(x, p[0], p[1])
    if kind == "pimf":
        return smf(x, p[0], p[1]) * zmf(x, p[2], p[3])
    if kind == "linsmf":
        a, b = p[:2]
        return np.clip((x - a) / (b - a), 0, 1) if b > a else (x >= a) * 1.0
    if kind == "linzmf":
        a, b = p[:2]
        return np.clip((b - x) / (b - a), 0, 1) if b > a else (x <= a) * 1.0
    raise AssertionError(kind)


def kinks(kind, p):
    if kind in ("trimf", "trapmf", "linsmf", "linzmf"):
        return list(p)
    if kind in ("smf", "zmf"):
        return [p[0], p[1], (p[0] + p[1]) / 2]
    if kind == "pimf":
        return [p[0], p[1], (p[0] + p[1]) / 2, p[2], p[3], (p[2] + p[3]) / 2]
    if kind == "gauss2mf":
        return [p[1], p[3]]
    if kind == "gbellmf":
        return [p[2]]
    if kind == "dsigmf" and p[0] != p[2]:
        return [(p[0] * p[1] - p[2] * p[3]) / (p[0] - p[2])]
    return []


class Reference:
    def __init__(self, path):
        s = parse(path)
        sys = s["System"]
        self.kind = unquote(sys["Type"][0])
        self.methods = {k: unquote(sys[k][0]) for k in list(METHODS) + ["DefuzzMethod"]}
        n_in = int(float(sys["NumInputs"][0]))
        n_out = int(float(sys["NumOutputs"][0]))

        def var(block):
            rng = numbers(block["Range"][0])
            return unquote(block["Name"][0]), rng, [(k, p) for k, p, _ in mf_entries(block)]

        self.inputs = [var(s[f"Input{i + 1}"]) for i in range(n_in)]
        self.outputs = [var(s[f"Output{j + 1}"]) for j in range(n_out)]
        self.rules = []
        for text, _ in s["Rules"]["_rules"]:
            m = re.fullmatch(r"([^,]*),([^(]*)\(([^)]*)\)\s*:\s*(\S+)", text)
            ante = [int(float(v)) for v in m.group(1).split()]
            cons = [int(float(v)) for v in m.group(2).split()]
            self.rules.append((ante, cons, float(m.group(3)), int(float(m.group(4)))))

    def strengths(self, x):
        AND = np.minimum if self.methods["AndMethod"] == "min" else np.multiply
        OR = np.maximum if self.methods["OrMethod"] == "max" else (lambda a, b: a + b - a * b)
        out = []
        for ante, cons, w, conn in self.rules:
            h = None
            for i, k in enumerate(ante):
                if k == 0:
                    continue
                kind, p = self.inputs[i][2][abs(k) - 1]
                mu = float(mf(kind, p, x[i]))
                mu = 1 - mu if k < 0 else mu
                h = mu if h is None else (AND(h, mu) if conn == 1 else OR(h, mu))
            out.append((w * h, cons))
        return out

    def evaluate(self, x):
        x = [min(max(v, rng[0]), rng[1]) for v, (_, rng, _) in zip(x, self.inputs)]
        fired = self.strengths(x)
        return [self.sugeno(x, fired, j) if self.kind == "sugeno" else self.mamdani(fired, j)
                for j in range(len(self.outputs))]

    def sugeno(self, x, fired, j):
        _, (lo, hi), terms = self.outputs[j]
        num = den = 0.0
        for h, cons in fired:
            k = cons[j]
            if k == 0 or h <= 0:
                continue
            kind, p = terms[k - 1]
            z = p[0] if kind == "constant" else float(np.dot(p[:len(x)], x) + p[len(x)])
            num += h * z
            den += h
        if den <= 0:
            return (lo + hi) / 2
        return num if self.methods["DefuzzMethod"] == "wtsum" else num / den

    def mamdani(self, fired, j, n=400_001):
        _, (lo, hi), terms = self.outputs[j]
        pts = [lo, hi]
        for kind, p in terms:
            pts += [v for v in kinks(kind, p) if lo < v < hi]
        extra = np.concatenate([[np.nextafter(v, -np.inf), v, np.nextafter(v, np.inf)] for v in pts])
        y = np.unique(np.clip(np.concatenate([np.linspace(lo, hi, n), extra]), lo, hi))
        agg = np.zeros_like(y)
        imp, aggm = self.methods["ImpMethod"], self.methods["AggMethod"]
        for h, cons in fired:
            k = cons[j]
            if k == 0 or h <= 0:
                continue
            kind, p = terms[k - 1]
            mu = mf(kind, p, y)
            z = np.minimum(h, mu) if imp == "min" else h * mu
            agg = np.maximum(agg, z) if aggm == "max" else (agg + z if aggm == "sum" else agg + z - agg * z)
        dy = np.diff(y)
        pieces = dy * (agg[1:] + agg[:-1]) / 2
        area = pieces.sum()
        method = self.methods["DefuzzMethod"]
        if area <= 0:
            return (lo + hi) / 2
        if method == "centroid":
            fy = agg * y
            return float((dy * (fy[1:] + fy[:-1]) / 2).sum() / area)
        if method == "bisector":
            cum = np.concatenate([[0], np.cumsum(pieces)])
            i = np.searchsorted(cum, area / 2)
            return float(np.interp(area / 2, cum[i - 1:i + 1], y[i - 1:i + 1]))
        top = agg.max()
        at = y[agg >= top - 1e-12]
        return float({"som": at.min(), "lom": at.max()}.get(method, at.mean()))


def run(ehctl, tmp_path, path, names, rows):
    write_csv(tmp_path / "in.csv", names, rows)
    return ehctl("fuzzy", "--fis", path, "--inputs", "in.csv", "--out", "out.csv")


def sample_inputs(ref, count=6, seed=7):
    rng = np.random.default_rng(seed)
    rows = [[rng.uniform(r[0], r[1]) for _, r, _ in ref.inputs] for _ in range(count)]
    rows.append([r[0] - 0.1 * (r[1] - r[0]) for _, r, _ in ref.inputs])  # below the range
    rows.append([(r[0] + r[1]) / 2 for _, r, _ in ref.inputs])
    return rows


def test_collection_is_the_72_files_of_fuzzylite_examples():
    assert len(FILES) == 72
    kinds = [unquote(parse(f)["System"]["Type"][0]) for f in FILES]
    assert (kinds.count("mamdani"), kinds.count("sugeno")) == (26, 43)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(COLLECTION)))
def test_collection_file(ehctl, tmp_path, path):
    sections = parse(path)
    bad = nonstandard(sections)
    ref = Reference(path) if not bad else None
    names = ([n for n, _, _ in ref.inputs] if ref else
             [unquote(sections[f"Input{i + 1}"]["Name"][0])
              for i in range(int(float(sections["System"]["NumInputs"][0])))])
    rows = sample_inputs(ref) if ref else [[0.0] * len(names)]
    r = run(ehctl, tmp_path, path, names, rows)
    if bad:
        assert r.returncode == 2, r.stderr
        lines = {line for line, _ in bad}
        m = re.search(re.escape(path.name) + r":(\d+): ", r.stderr)
        assert m and int(m.group(1)) in lines, (r.stderr, bad)
        token = dict(bad)[int(m.group(1))]
        assert f"'{token}'" in r.stderr or token in r.stderr, (r.stderr, token)
        return
    assert r.returncode == 0, r.stderr
    header, out = read_csv(tmp_path / "out.csv")
    n_in = len(names)
    for row, got in zip(rows, out):
        want = ref.evaluate(row)
        for j, (_, (lo, hi), _) in enumerate(ref.outputs):
            if ref.kind == "sugeno":
                tol = 1e-12 * max(hi - lo, abs(want[j]))
            else:
                tol = 1e-6 * (hi - lo)
            assert abs(got[n_in + j] - want[j]) <= tol, (row, j, got[n_in + j], want[j])
