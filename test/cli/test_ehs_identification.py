"""Issue 4, identification: the simulated rig experiments of `ehctl reproduce ehs`
(spring unhooked, friction from (p1 − p2)·A − m·a, no load cell) recover the plant's
true LuGre steady-state parameters within 10 %, the four-line fit within 5 % and σ0
within 3 %. The plant's friction is the seal family, not LuGre: seeds 1-5 give the
steady part within 6.4 % of Table 2 (σ2 (−) +5.7…+6.4 %, the same each seed: +1.9 %
is the best LuGre fit to the exact seal friction, the rest the stroke ripple left after
averaging the five spread starts per speed; with one start per speed it was +16-17 %). σ1 is not identifiable from the constant-acceleration runs at the rig's
sensor resolution; the report must say so, and the same fit on the plant's own
velocity and friction (the report's diagnosis, on the same runs with paper B's LuGre as
the plant's friction) must recover it within 10 %.

The truths are computed here, not read from the report: LuGre from paper B Table 2
(the plant's default true friction), the four lines by an independent least-squares
hinge fit (dense knot scan, numpy) to the exact F_ss on paper A's 5 mm/s grid. The
report's own "true" column is checked against that too.

One seed in CI (one reproduce run, ≈ 15 s). All five:
    EHCTL_ID_SEEDS=1,2,3,4,5 EHCTL_BIN=build/src/ehctl \
        .venv/bin/python -m pytest test/cli/test_ehs_identification.py -q
"""
import os
import re
import subprocess

import numpy as np
import pytest

from test_identify import SIGN, TABLE2, steady_force

SEEDS = [int(s) for s in os.environ.get("EHCTL_ID_SEEDS", "1").split(",")]
GRID = 0.005 * np.arange(1, 21)  # paper A §5.2: 5…100 mm/s per direction


def hinge_fit(speed, magnitude):
    """|F| = c0 + c1·s + c2·max(s − k, 0), least squares, knot k scanned in 10 µm/s steps
    between the second and the second-to-last speed; returns f_zero, v_min, f_min, f_max."""
    best = None
    for knot in np.arange(speed[1], speed[-2] + 1e-9, 1e-5):
        a = np.column_stack([np.ones_like(speed), speed, np.maximum(speed - knot, 0.0)])
        c, *_ = np.linalg.lstsq(a, magnitude, rcond=None)
        sse = float(np.sum((a @ c - magnitude) ** 2))
        if best is None or sse < best[0]:
            best = (sse, knot, c)
    _, knot, c = best
    f_min = c[0] + c[1] * knot
    f_max = f_min + (c[1] + c[2]) * (speed[-1] - knot)
    return {"f_zero [N]": c[0], "v_min [mm/s]": knot * 1e3, "f_min [N]": f_min,
            "f_max [N]": f_max}


def four_line_truth():
    truth = {}
    for branch, sign in SIGN.items():
        magnitude = np.abs(steady_force(TABLE2[branch], sign * GRID))
        truth[branch] = hinge_fit(GRID, magnitude)
    return truth


def dynamic_rows(report):
    """{(parameter, branch): cell text after the true value} of the LuGre dynamic rows,
    and the plant-truth σ1 pair from the diagnosis paragraph."""
    section = report.split("### Identification on the simulated rig", 1)[1].split("\n### ", 1)[0]
    rows = {}
    for m in re.finditer(r"^\| LuGre dynamic \| (σ0|σ1) \[[^]]+\] \((\+|−)\) \| (\S+) \| ([^|]+) \|",
                         section, re.M):
        branch = "positive" if m.group(2) == "+" else "negative"
        rows[(m.group(1), branch)] = (float(m.group(3)), m.group(4).strip())
    truth = re.search(r"\(1\) The plant's own velocity and friction at the 1 ms samples: "
                      r"σ1 = (\S+) \([^)]*\) \(\+\), (\S+) \([^)]*\) \(−\)", section)
    return rows, truth


def identification_rows(report):
    """{(model, parameter, branch): (true, recovered)} from the identification table."""
    section = report.split("### Identification on the simulated rig", 1)[1].split("\n### ", 1)[0]
    rows = {}
    for m in re.finditer(r"^\| (LuGre steady|four-line) \| (.+?) \((\+|−)\) \| (\S+) \| (\S+) \|",
                         section, re.M):
        branch = "positive" if m.group(3) == "+" else "negative"
        rows[(m.group(1), m.group(2), branch)] = (float(m.group(4)), float(m.group(5)))
    return rows


@pytest.fixture(scope="module")
def four_line_reference():
    return four_line_truth()


@pytest.mark.parametrize("seed", SEEDS)
def test_rig_identification_recovers_lugre_steady_four_line_and_sigma0(ehctl_bin, tmp_path, seed,
                                                                 four_line_reference):
    r = subprocess.run([str(ehctl_bin.resolve()), "reproduce", "ehs", "--out", "rep", "--no-plots",
                        "--seed", str(seed)], cwd=tmp_path, capture_output=True, text=True,
                       encoding="utf-8", timeout=600)
    assert r.returncode == 0, r.stderr
    assert not list((tmp_path / "rep").glob("*.png")), "--no-plots drew plots"
    assert list((tmp_path / "rep").glob("*.csv")), "the traces are written without plots"
    report = (tmp_path / "rep" / "report.md").read_text(encoding="utf-8")
    rows = identification_rows(report)

    lugre = {"F_c [N]": ("f_c", 1.0), "F_s [N]": ("f_s", 1.0), "v_s [mm/s]": ("v_s", 1e3),
             "σ2 [N·s/m]": ("sigma2", 1.0)}
    for branch in SIGN:
        for name, (key, unit) in lugre.items():
            _, recovered = rows[("LuGre steady", name, branch)]
            true = TABLE2[branch][key] * unit
            assert abs(recovered - true) <= 0.10 * true, (seed, branch, name, recovered, true)
        for name, true in four_line_reference[branch].items():
            reported_true, recovered = rows[("four-line", name, branch)]
            # the report's reference is the same fit (to its 2-decimal print)
            assert abs(reported_true - true) <= 0.002 * abs(true) + 0.01, (branch, name)
            assert abs(recovered - true) <= 0.05 * abs(true), (seed, branch, name, recovered, true)

    dynamic, plant_truth = dynamic_rows(report)
    assert plant_truth, "the σ1 diagnosis paragraph is missing"
    signal = re.search(r"along the (\d+) / (\d+) fitted rows raising σ1 from 1000 to 8000 N·s/m "
                       r"moves the modelled friction by (\S+) / (\S+) N rms", report)
    noise = float(re.search(r"a pressure-force noise of (\S+) N rms", report).group(1))
    fitted_rows = [int(signal.group(1)), int(signal.group(2))]
    change_rms = [float(signal.group(3)), float(signal.group(4))]
    for i, branch in enumerate(SIGN):
        _, sigma0 = dynamic[("σ0", branch)]
        true0 = TABLE2[branch]["sigma0"]
        assert abs(float(sigma0) - true0) <= 0.03 * true0, (seed, branch, sigma0)  # 1-5: <= 1.7 %
        # σ1: not a recovered value; the fit's value and a noise bound (SE ≥ …) instead
        reported_true, cell = dynamic[("σ1", branch)]
        assert reported_true == TABLE2[branch]["sigma1"]
        m = re.fullmatch(r"not identifiable: fit (\S+), SE ≥ (\d+)", cell)
        assert m, cell
        # the noise bound, by hand from the paragraph's figures: ∂F/∂σ1 = ż, so σ1 alone
        # (σ0 known) has SE = noise / (rms ż · sqrt(rows)); jointly with σ0 it can only be
        # larger (the report rounds the rms change to 2 digits, hence 0.9)
        single = noise * 7000 / (change_rms[i] * np.sqrt(fitted_rows[i]))
        assert float(m.group(2)) >= 0.9 * single, (seed, branch, m.group(2), single)
        # and it is what makes σ1 unknown: at least 20 % of the plant's σ1 (seeds 1-5: 42-61 %)
        assert float(m.group(2)) >= 0.2 * TABLE2[branch]["sigma1"], (seed, branch, m.group(2))
        # the fit itself works: on the plant's own velocity and friction, with the true
        # steady part, σ1 is recovered (seeds 1-5: -3.7 % / -3.4 %; the old fit, holding v_k: +94 % / +28 %)
        true1 = TABLE2[branch]["sigma1"]
        assert abs(float(plant_truth.group(1 + i)) - true1) <= 0.10 * true1, (seed, branch)
