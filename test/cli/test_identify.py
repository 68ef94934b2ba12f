"""ehctl identify: recover known parameters from seeded synthetic data."""
import re

import numpy as np
import pytest
import yaml

from conftest import read_csv, write_csv

# paper B Table 2, magnitudes
TABLE2 = {
    "positive": dict(f_c=163.152, f_s=456.037, v_s=0.00756, sigma0=2e6, sigma1=1000.0, sigma2=175.202),
    "negative": dict(f_c=194.730, f_s=372.657, v_s=0.00966, sigma0=6e5, sigma1=1000.0, sigma2=145.923),
}
SIGN = {"positive": 1.0, "negative": -1.0}
# lugre-steady experiment design (the same as test/identification/lugre_steady_fit_test.cpp):
# per direction 20 speeds log-spaced 0.5-20 mm/s and 20 linearly spaced 25-200 mm/s, REPS
# repetitions of each; see test_lugre_steady_recovers_table2.
SPEEDS = np.concatenate([np.logspace(np.log10(5e-4), np.log10(0.02), 20), np.linspace(0.025, 0.2, 20)])
REPS = 64


def steady_force(p, v):
    """LuGre steady state F_ss(v) = sgn(v)·g(v) + σ2·v, Gaussian g, branch p."""
    g = p["f_c"] + (p["f_s"] - p["f_c"]) * np.exp(-(v / p["v_s"]) ** 2)
    return np.sign(v) * g + p["sigma2"] * v


def rms_from_comment(text):
    m = re.search(r"rms residual: positive (\S+) N, negative (\S+) N", text)
    assert m, text
    return float(m.group(1)), float(m.group(2))


@pytest.mark.parametrize("seed", [20240, 20241, 20242])
def test_lugre_steady_recovers_table2(ehctl, tmp_path, seed):
    """Design: paper B Table 2 steady-state curve per direction; |v| at SPEEDS, 20
    levels log-spaced 0.5-20 mm/s (the Stribeck region: f_s, v_s) and 20 linearly
    spaced 25-200 mm/s (the viscous slope sigma2 against f_c), REPS = 64 repetitions of
    each level, both directions (5120 rows); additive Gaussian noise with σ = 1 % of
    that direction's F_s; three seeds; rows shuffled. Accept: f_c, f_s, v_s, sigma2
    within 5 % per direction, the fit at least as good as the truth (the least-squares
    optimum, not a nearby point), and the output is a loadable parameter file keeping
    sigma0, sigma1 from the defaults.

    Why this design: σ2 is only seen through σ2·v ≤ 35 N at 0.2 m/s against 4.6 N of
    noise, so it sets the size. Standard errors from the Jacobian at the truth,
    sqrt(diag((JᵀJ)⁻¹)·σ²), relative, positive / negative: f_c 0.15 / 0.11 %, f_s
    0.04 / 0.04 %, v_s 0.16 / 0.22 %, sigma2 1.17 / 1.23 %, so 5 % is ≥ 4 standard
    errors for every parameter and no seed passes or fails by luck (the former 30
    log-spaced levels × 5 repetitions left sigma2 at 5.6 / 5.8 %: 25 of 40 seeds
    failed). Checked through this tool on 60 seeds: none outside 5 %."""
    rng = np.random.default_rng(seed)
    v_all, f_all = [], []
    for branch, p in TABLE2.items():
        v = np.tile(SIGN[branch] * SPEEDS, REPS)
        f = steady_force(p, v) + rng.normal(0.0, 0.01 * p["f_s"], v.size)
        v_all.append(v)
        f_all.append(f)
    v_all, f_all = np.concatenate(v_all), np.concatenate(f_all)
    order = rng.permutation(v_all.size)  # the tool must not rely on the sample order
    write_csv(tmp_path / "ss.csv", ["v", "F"], zip(v_all[order], f_all[order]))

    r = ehctl("identify", "lugre-steady", "--data", "ss.csv", "--out", "fit.yaml")
    assert r.returncode == 0, r.stderr
    text = (tmp_path / "fit.yaml").read_text(encoding="utf-8")
    fitted = yaml.safe_load(text)["friction"]["lugre"]
    for branch, p in TABLE2.items():
        for key in ("f_c", "f_s", "v_s", "sigma2"):
            got = float(fitted[branch][key])
            assert abs(got - p[key]) <= 0.05 * p[key], (branch, key, got, p[key])
        for key in ("sigma0", "sigma1"):
            assert float(fitted[branch][key]) == p[key]

    rms_fit = rms_from_comment(text)
    for i, branch in enumerate(("positive", "negative")):
        mask = SIGN[branch] * v_all > 0
        residual_truth = steady_force(TABLE2[branch], v_all[mask]) - f_all[mask]
        rms_truth = np.sqrt(np.mean(residual_truth ** 2))
        fitted_p = {k: float(x) for k, x in fitted[branch].items()}
        residual_fit = steady_force(fitted_p, v_all[mask]) - f_all[mask]
        rms_fit_here = np.sqrt(np.mean(residual_fit ** 2))
        assert rms_fit[i] <= rms_truth * (1 + 1e-9), (branch, rms_fit[i], rms_truth)
        assert abs(rms_fit_here - rms_fit[i]) <= 1e-9 * rms_truth  # comment matches the values

    # the fit is a --params file
    r = ehctl("params", "friction", "--params", "fit.yaml")
    assert r.returncode == 0, r.stderr
    assert float(yaml.safe_load(r.stdout)["friction"]["lugre"]["positive"]["f_c"]) == \
        float(fitted["positive"]["f_c"])


def four_line_force(branch, speed):
    low = branch["f_zero"] + (branch["f_min"] - branch["f_zero"]) * speed / branch["v_min"]
    high = branch["f_min"] + (branch["f_max"] - branch["f_min"]) * (speed - branch["v_min"]) / (
        branch["v_max"] - branch["v_min"])
    return np.where(speed <= branch["v_min"], low, high)


def test_four_line_recovers_default_lines(ehctl, tmp_path):
    """Design: the default four-line model (the tool's own defaults) sampled on a
    −0.1..0.1 m/s grid in 5 mm/s steps (0 left out), 5 repetitions, Gaussian noise of
    0.1 N (≈0.02 % of f_zero), seed 7. Accept: f_zero, v_min, f_min, the force at 0.1
    m/s and both slopes per direction within 2 %."""
    defaults = yaml.safe_load(ehctl("params", "friction").stdout)["friction"]["four_line"]
    truth = {b: {k: float(x) for k, x in defaults[b].items()} for b in ("positive", "negative")}
    rng = np.random.default_rng(7)
    grid = np.round(np.arange(-20, 21) * 0.005, 10)
    grid = grid[grid != 0]
    v = np.tile(grid, 5)
    f = np.where(v > 0, four_line_force(truth["positive"], np.abs(v)),
                 -four_line_force(truth["negative"], np.abs(v)))
    f = f + rng.normal(0.0, 0.1, v.size)
    write_csv(tmp_path / "fl.csv", ["v", "F"], zip(v, f))

    r = ehctl("identify", "four-line", "--data", "fl.csv")
    assert r.returncode == 0, r.stderr
    fitted_doc = yaml.safe_load(r.stdout)
    assert set(fitted_doc["friction"]) == {"four_line"}
    fitted = {b: {k: float(x) for k, x in fitted_doc["friction"]["four_line"][b].items()}
              for b in ("positive", "negative")}
    for branch in ("positive", "negative"):
        t, g = truth[branch], fitted[branch]
        for key in ("f_zero", "v_min", "f_min"):
            assert abs(g[key] - t[key]) <= 0.02 * abs(t[key]), (branch, key, g[key], t[key])
        f_end_fit = float(four_line_force(g, np.array(0.1)))
        assert abs(f_end_fit - t["f_max"]) <= 0.02 * t["f_max"]
        slope = lambda b: ((b["f_min"] - b["f_zero"]) / b["v_min"],
                           (b["f_max"] - b["f_min"]) / (b["v_max"] - b["v_min"]))
        for got, want in zip(slope(g), slope(t)):
            assert abs(got - want) <= 0.02 * abs(want), (branch, got, want)
    rms = rms_from_comment(r.stdout)
    assert all(0.05 < x < 0.2 for x in rms), rms  # about the 0.1 N noise


def test_lugre_dynamic_recovers_sigma0(ehctl, tmp_path):
    """Design: noise-free constant-acceleration start-up runs made by `ehctl friction
    --model lugre` itself (1 ms samples, 0.3 s, from rest, v_k = a·t_k), accelerations
    ±0.005 and ±0.02 m/s², with σ0 = 1.2e6 / 9e5 N/m (not the defaults, so a fit that
    returns its starting point fails) and Table 2 otherwise. The fit gets the steady
    part from the defaults. Accept: σ0 per direction within 5 %."""
    sigma0 = {"positive": 1.2e6, "negative": 9e5}
    sets = [f"--set=friction.lugre.{b}.sigma0={s!r}" for b, s in sigma0.items()]
    t = np.arange(301) * 1e-3
    rows = []
    for run, a in enumerate((0.005, 0.02, -0.005, -0.02)):
        write_csv(tmp_path / "run.csv", ["t", "v"], zip(t, a * t))
        r = ehctl("friction", "--model", "lugre", "--velocity", "run.csv", "--out", "run_out.csv", *sets)
        assert r.returncode == 0, r.stderr
        header, out = read_csv(tmp_path / "run_out.csv")
        assert header == ["t", "v", "F", "z"]
        rows += [(run, tk, vk, fk) for tk, vk, fk in out[:, :3]]
    write_csv(tmp_path / "dyn.csv", ["run", "t", "v", "F"], [(str(r), tk, vk, fk) for r, tk, vk, fk in rows])

    r = ehctl("identify", "lugre-dynamic", "--data", "dyn.csv")
    assert r.returncode == 0, r.stderr
    fitted = yaml.safe_load(r.stdout)["friction"]["lugre"]
    for branch, want in sigma0.items():
        got = float(fitted[branch]["sigma0"])
        assert abs(got - want) <= 0.05 * want, (branch, got, want)
        for key in ("f_c", "f_s", "v_s", "sigma2"):  # steady part passed through
            assert float(fitted[branch][key]) == TABLE2[branch][key]
    assert "4 runs" in r.stdout


def test_ps_curve_is_the_map_the_controller_uses(ehctl, tmp_path):
    """identify ps-curve measures the brake's P-S curve (paper A 4.2) and prints it as
    controller.map; a sim given that file runs exactly as one that measures it."""
    r = ehctl("identify", "ps-curve", "--out", "ps.yaml")
    assert r.returncode == 0, r.stderr
    doc = yaml.safe_load((tmp_path / "ps.yaml").read_text(encoding="utf-8"))
    fit = doc["controller"]["map"]
    assert doc["controller"]["identify_map"] is False
    assert fit["idle_stroke"] == pytest.approx(2.8e-3, abs=0.1e-3)  # the brake's geometry
    assert fit["a"] > 5e8  # this brake: ~10 MPa per 10 mm of push rod past the idle stroke

    def pedal_metrics(*extra):
        r = ehctl("sim", "ehb-pedal", "--json", "out.json", *extra)
        assert r.returncode == 0, r.stderr
        return (tmp_path / "out.json").read_text(encoding="utf-8")

    assert pedal_metrics("--params", "ps.yaml") == pedal_metrics()
    # A wrong map changes the run: the file's values are the ones used.
    assert pedal_metrics("--params", "ps.yaml", "--set", "controller.map.a=2e8") != pedal_metrics()


def test_ps_curve_follows_the_plant_geometry(ehctl, tmp_path):
    r = ehctl("identify", "ps-curve", "--set", "plant.circuit.pad_clearance=2e-4")
    assert r.returncode == 0, r.stderr
    idle = yaml.safe_load(r.stdout)["controller"]["map"]["idle_stroke"]
    # 0.2 mm pedal port + 0.8 mm master port + 0.2 mm x A_w/A_m of clearance
    assert idle == pytest.approx(0.2e-3 + 0.8e-3 + 2e-4 * 6.8487e-3 / 3.8777e-4, abs=0.1e-3)
