"""The campaign spec (YAML): reading, checking against ehctl, and the run plan.

Every error is a SpecError "SPEC:LINE:COL: what" (exit 2). Which parameter keys exist
and which values are valid is asked of ehctl itself (`ehctl params SET` for the
nominal values, `ehctl params SET --set key=value` for each value a distribution can
reach, one nominal `ehctl sim` per scenario x controller x compensation), so nothing
here repeats the C++ validation.

Determinism: the parameter draw of sample j depends only on (seed, j) through numpy
SeedSequence children (seed, spawn_key=(j, ...)); run i is sample i // cases with case
i % cases, so every case sees the same drawn plants (common random numbers).
"""
import copy
import hashlib
import json
import math
import re
import subprocess
import zlib

import numpy as np
import yaml

import campaign_runs

TOP_KEYS = ("name", "seed", "scenarios", "controllers", "friction_comp", "samples", "grid",
            "repeats", "sim_seed", "timeout_s", "parameters")
DISTRIBUTIONS = ("uniform", "normal", "list", "linspace")
# Interior point checked besides the ends of a range: not a round fraction, so that a
# whole-number parameter (e.g. sensors.pressure_bits) is caught before the campaign.
INTERIOR = 0.3819660112501051
NORMAL_TRUNCATE = 3.0  # normal draws are redrawn outside mean +- 3 std unless `truncate`


class SpecError(Exception):
    def __init__(self, path, node, message):
        where = path if node is None else \
            f"{path}:{node.start_mark.line + 1}:{node.start_mark.column + 1}"
        super().__init__(f"{where}: {message}")


class SpecLoader(yaml.SafeLoader):
    """YAML 1.2 booleans and floats: `on`/`off`/`yes`/`no` stay strings (friction_comp:
    [on, off]) and 1e9 is a number, as yaml-cpp (ehctl's parameter files) reads them."""


_BOOL, _FLOAT = "tag:yaml.org,2002:bool", "tag:yaml.org,2002:float"
SpecLoader.yaml_implicit_resolvers = copy.deepcopy(yaml.SafeLoader.yaml_implicit_resolvers)
for _first, _resolvers in SpecLoader.yaml_implicit_resolvers.items():
    _resolvers[:] = [(tag, rx) for tag, rx in _resolvers if tag not in (_BOOL, _FLOAT)]
SpecLoader.add_implicit_resolver(_BOOL, re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                                 list("tTfF"))
SpecLoader.add_implicit_resolver(
    _FLOAT, re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                       r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"), list("-+0123456789."))


def set_text(value):
    """A value as passed to --set: the shortest decimal that reads back to the same double."""
    if isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return str(int(value))
    return repr(float(value))


def family_of(scenario):
    """The parameter set an `ehctl sim` scenario reads: the plant its name starts with
    (ehb-* the `ehb` set, ehs-* `ehs`, dcm-* `dcm`)."""
    return scenario.split("-", 1)[0]


def flatten(tree, prefix=""):
    flat = {}
    for key, value in (tree or {}).items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten(value, dotted + "."))
        else:
            flat[dotted] = value
    return flat


class Parameter:
    """One `--set` key and how its value is chosen: fixed, uniform, normal, list, linspace."""

    def __init__(self, key, kind, args, relative, truncate, node):
        self.key, self.kind, self.args, self.relative = key, kind, args, relative
        self.truncate, self.node = truncate, node
        self.nominal = None  # the ehctl default, for relative distributions

    def _abs(self, x):
        return x * self.nominal if self.relative else x

    def grid_values(self):
        if self.kind == "fixed":
            return [self.args]
        if self.kind == "list":
            return [self._abs(v) for v in self.args]
        if self.kind == "linspace":
            lo, hi, n = self.args
            return [self._abs(float(v)) for v in np.linspace(lo, hi, n)]
        return None  # uniform, normal: not a grid

    def size(self):
        """How many grid values (before the nominal is known)."""
        if self.kind == "fixed":
            return 1
        return len(self.args) if self.kind == "list" else self.args[2]  # linspace

    def center(self):
        if self.kind == "uniform":
            return self._abs(0.5 * (self.args[0] + self.args[1]))
        if self.kind == "normal":
            return self._abs(self.args[0])
        return self.grid_values()[0]

    def check_values(self):
        """Values the distribution can reach that ehctl must accept."""
        if self.kind == "uniform":
            lo, hi = self.args
            return [self._abs(lo), self._abs(lo + INTERIOR * (hi - lo)), self._abs(hi)]
        if self.kind == "normal":
            mean, std = self.args
            k = self.truncate
            return [self._abs(mean - k * std), self._abs(mean), self._abs(mean + k * std)]
        return self.grid_values()

    def draw(self, rng):
        if self.kind == "uniform":
            return self._abs(float(rng.uniform(self.args[0], self.args[1])))
        if self.kind == "normal":
            mean, std = self.args
            while True:
                x = float(rng.normal(mean, std))
                if abs(x - mean) <= self.truncate * std:
                    return self._abs(x)
        values = self.grid_values()
        return values[int(rng.integers(len(values)))]

    def describe(self):
        if self.kind == "fixed":
            return f"= {set_text(self.args)}"
        rel = " x nominal" if self.relative else ""
        args = ", ".join(set_text(a) for a in self.args)
        return f"{self.kind} [{args}]{rel}"

    def is_numeric(self):
        return all(not isinstance(v, str) for v in self.check_values())

    def fingerprint(self):
        return [self.key, self.kind, self.args, self.relative, self.truncate, self.nominal]


class Campaign:
    def __init__(self, path):
        self.path = path
        self.name = ""
        self.seed = 0
        self.cases = []          # dicts: scenario, controller, friction_comp, nominal metrics
        self.parameters = []     # Parameter, in spec order
        self.grid = False
        self.samples = 0         # random mode: draws; grid mode: grid points x repeats
        self.repeats = 1
        self.sim_seed = None     # None: drawn per sample; an int: every run's --seed
        self.timeout_s = 300.0
        self.grid_sizes = []

    @property
    def n_runs(self):
        return self.samples * len(self.cases)

    def fingerprint(self):
        plan = {"seed": self.seed, "cases": [[c["scenario"], c["controller"], c["friction_comp"]]
                                             for c in self.cases],
                "parameters": [p.fingerprint() for p in self.parameters], "grid": self.grid,
                "samples": self.samples, "repeats": self.repeats, "sim_seed": self.sim_seed,
                "timeout_s": self.timeout_s}
        return hashlib.sha256(json.dumps(plan, sort_keys=True).encode()).hexdigest()[:16]

    def draw(self, j):
        """(sim seed, {key: value}) of sample j; a function of (seed, j) only."""
        if self.sim_seed is not None:
            seed = self.sim_seed
        else:
            seed = int(np.random.SeedSequence(self.seed, spawn_key=(j, 0)).generate_state(1)[0])
        values = {}
        if self.grid:
            point = j // self.repeats
            for p, size in zip(reversed(self.parameters), reversed(self.grid_sizes)):
                values[p.key] = p.grid_values()[point % size]
                point //= size
            values = {p.key: values[p.key] for p in self.parameters}
        else:
            for p in self.parameters:
                ss = np.random.SeedSequence(self.seed, spawn_key=(j, 1 + zlib.crc32(p.key.encode())))
                values[p.key] = p.draw(np.random.default_rng(ss))
        return seed, values

    def run(self, i):
        """The run dict of campaign_runs for run i."""
        j, c = divmod(i, len(self.cases))
        case = self.cases[c]
        seed, values = self.draw(j)
        return {"run": i, "sample": j, "scenario": case["scenario"],
                "controller": case["controller"], "friction_comp": case["friction_comp"],
                "seed": seed, "sets": [[k, set_text(v)] for k, v in values.items()],
                "values": values}


# ---- reading ----------------------------------------------------------------------

def _mapping(path, node, what):
    if not isinstance(node, yaml.MappingNode):
        raise SpecError(path, node, f"{what} must be a mapping")
    items = []
    for k, v in node.value:
        if not isinstance(k, yaml.ScalarNode):
            raise SpecError(path, k, f"{what}: keys must be plain names")
        items.append((k.value, k, v))
    return items


def _scalar(loader, path, node, what):
    if not isinstance(node, yaml.ScalarNode):
        raise SpecError(path, node, f"{what} must be a single value")
    return loader.construct_object(node)


def _number(loader, path, node, what, integer=False, minimum=None):
    value = _scalar(loader, path, node, what)
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or (not integer and not math.isfinite(value)):
        raise SpecError(path, node, f"{what} must be {'a whole number' if integer else 'a number'}, "
                                    f"got {node.value!r}")
    if minimum is not None and value < minimum:
        raise SpecError(path, node, f"{what} must be >= {minimum}, got {value}")
    return value


def _names(loader, path, node, what):
    if isinstance(node, yaml.ScalarNode):
        nodes = [node]
    elif isinstance(node, yaml.SequenceNode):
        nodes = node.value
    else:
        raise SpecError(path, node, f"{what} must be a name or a list of names")
    if not nodes:
        raise SpecError(path, node, f"{what} is empty: the campaign would have zero runs")
    out = []
    for n in nodes:
        value = _scalar(loader, path, n, what)
        if not isinstance(value, str) or not value:
            raise SpecError(path, n, f"{what}: expected a name, got {n.value!r}")
        out.append((value, n))
    return out


def _parameter(loader, path, key, key_node, node):
    if isinstance(node, yaml.ScalarNode):
        value = loader.construct_object(node)
        if isinstance(value, bool) or value is None:
            raise SpecError(path, node, f"{key}: expected a number, a name or a distribution")
        return Parameter(key, "fixed", value, False, None, node)
    items = _mapping(path, node, key)
    kinds = [(k, kn, v) for k, kn, v in items if k in DISTRIBUTIONS]
    if len(kinds) != 1:
        raise SpecError(path, node, f"{key}: give exactly one of {', '.join(DISTRIBUTIONS)}")
    kind, _, args_node = kinds[0]
    relative, truncate = False, NORMAL_TRUNCATE
    for k, kn, v in items:
        if k == "relative":
            relative = _scalar(loader, path, v, f"{key}.relative")
            if not isinstance(relative, bool):
                raise SpecError(path, v, f"{key}.relative must be true or false")
        elif k == "truncate":
            if kind != "normal":
                raise SpecError(path, kn, f"{key}: truncate applies to normal only")
            truncate = _number(loader, path, v, f"{key}.truncate")
            if truncate <= 0:
                raise SpecError(path, v, f"{key}.truncate must be > 0 (standard deviations)")
        elif k not in DISTRIBUTIONS:
            raise SpecError(path, kn, f"{key}: unknown field '{k}' (expected one of "
                                      f"{', '.join(DISTRIBUTIONS)}, relative, truncate)")
    if not isinstance(args_node, yaml.SequenceNode):
        raise SpecError(path, args_node, f"{key}: {kind} takes a list")
    if kind == "list":
        args = [_scalar(loader, path, n, f"{key}.list") for n in args_node.value]
        if not args:
            raise SpecError(path, args_node, f"{key}: empty list: the campaign would have zero runs")
        for n, a in zip(args_node.value, args):
            if isinstance(a, bool) or a is None or (relative and isinstance(a, str)):
                raise SpecError(path, n, f"{key}: list values must be numbers"
                                         f"{'' if relative else ' or names'}")
        return Parameter(key, kind, args, relative, None, args_node)
    count = {"uniform": 2, "normal": 2, "linspace": 3}[kind]
    if len(args_node.value) != count:
        form = {"uniform": "[low, high]", "normal": "[mean, std]", "linspace": "[low, high, n]"}
        raise SpecError(path, args_node, f"{key}: {kind} takes {form[kind]}")
    args = [_number(loader, path, n, f"{key}.{kind}", integer=(kind == "linspace" and i == 2))
            for i, n in enumerate(args_node.value)]
    if kind in ("uniform", "linspace") and args[0] > args[1]:
        raise SpecError(path, args_node, f"{key}: {kind} low {args[0]} > high {args[1]}")
    if kind == "normal" and args[1] < 0:
        raise SpecError(path, args_node, f"{key}: normal std must be >= 0")
    if kind == "linspace" and args[2] < 1:
        raise SpecError(path, args_node.value[2],
                        f"{key}: linspace needs n >= 1: the campaign would have zero runs")
    return Parameter(key, kind, args, relative, truncate if kind == "normal" else None, args_node)


def load(path, ehctl):
    """Read and check the spec at `path` with the ehctl binary `ehctl`; a Campaign."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise SpecError(path, None, f"cannot read the spec: {e.strerror}")
    loader = SpecLoader(text)
    try:
        root = loader.get_single_node()
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else path
        raise SpecError(where, None, f"not valid YAML: {getattr(e, 'problem', e)}")
    if root is None:
        raise SpecError(path, None, "the spec is empty")
    top = {}
    for key, key_node, value_node in _mapping(path, root, "the spec"):
        if key not in TOP_KEYS:
            raise SpecError(path, key_node, f"unknown key '{key}' (expected one of: "
                                            f"{', '.join(TOP_KEYS)})")
        top[key] = (key_node, value_node)

    c = Campaign(path)
    if "name" in top:
        c.name = str(_scalar(loader, path, top["name"][1], "name"))
    if "seed" not in top:
        raise SpecError(path, root, "missing 'seed' (a whole number >= 0)")
    c.seed = _number(loader, path, top["seed"][1], "seed", integer=True, minimum=0)
    if "scenarios" not in top:
        raise SpecError(path, root, "missing 'scenarios' (e.g. [ehb-pedal])")
    scenarios = _names(loader, path, top["scenarios"][1], "scenarios")
    controllers = _names(loader, path, top["controllers"][1], "controllers") \
        if "controllers" in top else [("", None)]
    comps = _names(loader, path, top["friction_comp"][1], "friction_comp") \
        if "friction_comp" in top else [("", None)]
    if "timeout_s" in top:
        c.timeout_s = float(_number(loader, path, top["timeout_s"][1], "timeout_s"))
        if c.timeout_s <= 0:
            raise SpecError(path, top["timeout_s"][1], "timeout_s must be > 0")
    if "sim_seed" in top:
        node = top["sim_seed"][1]
        value = _scalar(loader, path, node, "sim_seed")
        if value != "per-sample":
            c.sim_seed = _number(loader, path, node, "sim_seed ('per-sample' or a whole number)",
                                 integer=True, minimum=0)

    params_node = top.get("parameters", (None, None))[1]
    seen = set()
    if params_node is not None and not (isinstance(params_node, yaml.ScalarNode)
                                        and params_node.value == ""):
        for key, key_node, node in _mapping(path, params_node, "parameters"):
            if key in seen:
                raise SpecError(path, key_node, f"parameter {key} given twice")
            seen.add(key)
            c.parameters.append(_parameter(loader, path, key, key_node, node))

    c.grid = "grid" in top and _scalar(loader, path, top["grid"][1], "grid") is True
    if "grid" in top and not isinstance(_scalar(loader, path, top["grid"][1], "grid"), bool):
        raise SpecError(path, top["grid"][1], "grid must be true or false")
    if c.grid:
        if "samples" in top:
            raise SpecError(path, top["samples"][0], "give samples or grid: true, not both")
        for p in c.parameters:
            if p.kind in ("uniform", "normal"):
                raise SpecError(path, p.node, f"{p.key}: a grid takes list or linspace, not {p.kind}")
        if "repeats" in top:
            c.repeats = _number(loader, path, top["repeats"][1], "repeats", integer=True)
            if c.repeats < 1:
                raise SpecError(path, top["repeats"][1], "repeats must be >= 1: zero runs")
        c.grid_sizes = [p.size() for p in c.parameters]
        c.samples = int(np.prod(c.grid_sizes, dtype=np.int64)) * c.repeats
    else:
        if "repeats" in top:
            raise SpecError(path, top["repeats"][0], "repeats applies to grid: true only")
        if "samples" not in top:
            raise SpecError(path, root, "missing 'samples' (random draws) or 'grid: true'")
        c.samples = _number(loader, path, top["samples"][1], "samples", integer=True)
        if c.samples < 1:
            raise SpecError(path, top["samples"][1],
                            f"samples must be >= 1, got {c.samples}: the campaign would have zero runs")

    _check_with_ehctl(c, ehctl, path, scenarios, controllers, comps)
    return c


# ---- asking ehctl -----------------------------------------------------------------

def _ehctl(ehctl, *args):
    try:
        return subprocess.run([str(ehctl), *args], capture_output=True, text=True, timeout=600)
    except OSError as e:
        raise RuntimeError(f"cannot run {ehctl}: {e}")


def _message(proc):
    text = proc.stderr.strip().splitlines()
    line = text[-1] if text else f"exit {proc.returncode}"
    return line[len("error: "):] if line.startswith("error: ") else line


def nominal_values(ehctl, family):
    proc = _ehctl(ehctl, "params", family)
    if proc.returncode != 0:
        raise RuntimeError(f"`{ehctl} params {family}` failed: {_message(proc)}")
    flat = flatten(yaml.load(proc.stdout, Loader=SpecLoader))
    for k, v in flat.items():
        if isinstance(v, str):
            try:
                flat[k] = float(v)
            except ValueError:
                pass
    return flat


def _check_with_ehctl(c, ehctl, path, scenarios, controllers, comps):
    families = sorted({family_of(s) for s, _ in scenarios})
    for family in families:
        nominal = nominal_values(ehctl, family)
        for p in c.parameters:
            if p.key not in nominal:
                proc = _ehctl(ehctl, "params", family, "--set", f"{p.key}=0")
                reason = _message(proc) if proc.returncode == 2 else "unknown key"
                raise SpecError(path, p.node, f"{p.key} is not a parameter of the {family} "
                                              f"scenarios (`ehctl params {family}`): {reason}")
            if p.relative:
                if isinstance(nominal[p.key], str):
                    raise SpecError(path, p.node, f"{p.key}: relative needs a numeric parameter, "
                                                  f"its nominal is '{nominal[p.key]}'")
                if p.nominal is not None and p.nominal != nominal[p.key]:
                    raise SpecError(path, p.node, f"{p.key}: relative, but the EHB and EHS "
                                                  f"nominals differ")
                p.nominal = float(nominal[p.key])
        # Each reachable value of one parameter, the others at their centre.
        centre = [["--set", f"{p.key}={set_text(p.center())}"] for p in c.parameters]
        for index, p in enumerate(c.parameters):
            others = [a for i, pair in enumerate(centre) if i != index for a in pair]
            for value in p.check_values():
                proc = _ehctl(ehctl, "params", family, *others, "--set", f"{p.key}={set_text(value)}")
                if proc.returncode == 2:
                    raise SpecError(path, p.node, f"{p.key}: {p.describe()} reaches {set_text(value)}, "
                                                  f"which ehctl refuses: {_message(proc)}")
                if proc.returncode != 0:
                    raise RuntimeError(f"ehctl params failed: {_message(proc)}")
        kinds = {p.key: p.is_numeric() for p in c.parameters}
        for p in c.parameters:
            values = p.check_values()
            if not kinds[p.key] and any(not isinstance(v, str) for v in values):
                raise SpecError(path, p.node, f"{p.key}: mixes numbers and names")

    # One nominal run per case: ehctl checks the scenario, controller and compensation
    # names (and resolves the defaults); its metrics are the summary's reference.
    seen = set()
    for scenario, s_node in scenarios:
        for controller, c_node in controllers:
            for comp, f_node in comps:
                argv = [str(ehctl), "sim", scenario, "--json", "-"]
                if controller:
                    argv += ["--controller", controller]
                if comp:
                    argv += ["--friction-comp", comp]
                proc = subprocess.run(argv, capture_output=True, text=True, timeout=c.timeout_s)
                if proc.returncode == 2:
                    message = _message(proc)
                    node = c_node if "--controller" in message else \
                        f_node if "--friction-comp" in message else s_node
                    raise SpecError(path, node or s_node, message)
                if proc.returncode != 0:
                    raise RuntimeError(f"the nominal run `{' '.join(argv)}` failed: {_message(proc)}")
                summary, _ = json.JSONDecoder().raw_decode(proc.stdout.lstrip())
                key = (summary["scenario"], summary["controller"], summary["friction_comp"])
                if key in seen:
                    raise SpecError(path, f_node or c_node or s_node,
                                    f"case {' / '.join(key)} appears twice (e.g. off and none)")
                seen.add(key)
                c.cases.append({"scenario": key[0], "controller": key[1], "friction_comp": key[2],
                                "nominal": campaign_runs.parse_summary(proc.stdout)})
