"""ehctl friction: forces along hand-made velocity trajectories, against hand computation
and an independent numpy LuGre with the exact sample-and-hold bristle update."""
import numpy as np
import pytest

from conftest import read_csv, write_csv

# paper B Table 2 (the tool's defaults), magnitudes
POS = dict(f_c=163.152, f_s=456.037, v_s=0.00756, sigma0=2e6, sigma1=1000.0, sigma2=175.202)
NEG = dict(f_c=194.730, f_s=372.657, v_s=0.00966, sigma0=6e5, sigma1=1000.0, sigma2=145.923)


def run_model(ehctl, tmp_path, model, t, v, *extra):
    write_csv(tmp_path / "in.csv", ["t", "v"], zip(t, v))
    r = ehctl("friction", "--model", model, "--velocity", "in.csv", "--out", "out.csv", *extra)
    assert r.returncode == 0, r.stderr
    return read_csv(tmp_path / "out.csv")


def test_coulomb_viscous_by_hand(ehctl, tmp_path):
    v = [0.05, -0.02, 0.0, 0.1, -0.2]
    header, out = run_model(ehctl, tmp_path, "coulomb-viscous", [0, 1, 2, 3, 4], v)
    assert header == ["t", "v", "F"]
    expected = [163.152 + 175.202 * 0.05,
                -194.730 + 145.923 * -0.02,
                0.0,
                163.152 + 175.202 * 0.1,
                -194.730 + 145.923 * -0.2]
    np.testing.assert_allclose(out[:, 0], [0, 1, 2, 3, 4])
    np.testing.assert_allclose(out[:, 1], v)
    np.testing.assert_allclose(out[:, 2], expected, rtol=1e-14, atol=1e-12)


def test_tustin_by_hand_both_shapes(ehctl, tmp_path):
    v = [0.01, -0.005, 0.0, 0.003]
    t = [0.0, 0.5, 0.7, 1.0]
    _, out = run_model(ehctl, tmp_path, "tustin", t, v)
    expected = [
        163.152 + (456.037 - 163.152) * np.exp(-0.01 / 0.00756) + 175.202 * 0.01,
        -(194.730 + (372.657 - 194.730) * np.exp(-0.005 / 0.00966)) + 145.923 * -0.005,
        0.0,
        163.152 + (456.037 - 163.152) * np.exp(-0.003 / 0.00756) + 175.202 * 0.003,
    ]
    np.testing.assert_allclose(out[:, 2], expected, rtol=1e-13)

    _, out = run_model(ehctl, tmp_path, "tustin", t, v, "--set", "friction.tustin.shape=gaussian",
                       "--set", "friction.tustin.positive.f_v=0")
    expected_gauss = [
        163.152 + (456.037 - 163.152) * np.exp(-(0.01 / 0.00756) ** 2),
        -(194.730 + (372.657 - 194.730) * np.exp(-(0.005 / 0.00966) ** 2)) + 145.923 * -0.005,
        0.0,
        163.152 + (456.037 - 163.152) * np.exp(-(0.003 / 0.00756) ** 2),
    ]
    np.testing.assert_allclose(out[:, 2], expected_gauss, rtol=1e-13)


def test_columns_found_by_name_extra_columns_ignored(ehctl, tmp_path):
    with open(tmp_path / "in.csv", "w") as f:
        f.write("label, v ,extra,t\nA,0.05,9,0\nB,-0.02,9,0.001\n")
    r = ehctl("friction", "--model", "coulomb-viscous", "--velocity", "in.csv", "--out", "-")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "t,v,F"
    assert [float(x) for x in lines[1].split(",")] == [0.0, 0.05, 163.152 + 175.202 * 0.05]


def g(branch, v):
    return branch["f_c"] + (branch["f_s"] - branch["f_c"]) * np.exp(-(v / branch["v_s"]) ** 2)


def test_lugre_steady_by_hand(ehctl, tmp_path):
    v = np.array([0.001, 0.01, -0.004, 0.0, 0.2])
    _, out = run_model(ehctl, tmp_path, "lugre-steady", np.arange(5.0), v)
    expected = [g(POS, x) + POS["sigma2"] * x if x > 0 else
                (-g(NEG, x) + NEG["sigma2"] * x if x < 0 else 0.0) for x in v]
    np.testing.assert_allclose(out[:, 2], expected, rtol=1e-13)


def lugre_reference(t, v):
    """Independent LuGre: F_k from z_k and v_k, then z_{k+1} = z_ss + (z_k − z_ss)·exp(−b·h)
    with b = σ0|v_k|/g(v_k), z_ss = v_k/b, h = t_{k+1} − t_k (v held over the step).
    The branch follows sgn(v) (kept at v = 0); on a switch z is rescaled so that the
    bristle force σ0·z is continuous. The z column is the state as stored (under the
    branch it was built in)."""
    z = 0.0
    positive = True
    zs, fs = [], []
    for k in range(len(t)):
        vk = v[k]
        zs.append(z)
        now_positive = True if vk > 0 else (False if vk < 0 else positive)
        if now_positive != positive:
            z *= (POS if positive else NEG)["sigma0"] / (POS if now_positive else NEG)["sigma0"]
            positive = now_positive
        p = POS if positive else NEG
        gk = g(p, vk)
        zdot = vk - p["sigma0"] * abs(vk) * z / gk
        fs.append(p["sigma0"] * z + p["sigma1"] * zdot + p["sigma2"] * vk)
        if k + 1 < len(t) and vk != 0:
            b = p["sigma0"] * abs(vk) / gk
            z_ss = vk / b
            z = z_ss + (z - z_ss) * np.exp(-b * (t[k + 1] - t[k]))
    return np.array(zs), np.array(fs)


def test_lugre_row0_and_exact_update(ehctl, tmp_path):
    # Slow speeds and uneven steps keep b·h in 0.01..10, where the update matters, plus
    # a reversal, a rest sample and a fast sample (b·h ≫ 1: z jumps to z_ss).
    v = np.array([2e-5, 5e-5, 1e-4, 3e-4, 1e-3, 2e-4, 0.0, -5e-5, -2e-4, -1e-3, -3e-5, 4e-5,
                  0.05, 1e-5])
    h = np.array([1e-3, 2e-3, 5e-4, 1e-3, 1e-3, 3e-3, 1e-3, 2e-3, 1e-3, 1e-3, 4e-3, 1e-3, 1e-3])
    t = np.concatenate([[0.0], np.cumsum(h)])
    header, out = run_model(ehctl, tmp_path, "lugre", t, v)
    assert header == ["t", "v", "F", "z"]
    # row 0: z = 0, so dz/dt = v and F = σ1·v0 + σ2·v0
    assert out[0, 3] == 0.0
    assert out[0, 2] == pytest.approx((POS["sigma1"] + POS["sigma2"]) * v[0], rel=1e-14)
    z_ref, f_ref = lugre_reference(t, v)
    np.testing.assert_allclose(out[:, 3], z_ref, rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(out[:, 2], f_ref, rtol=1e-8, atol=1e-8)
    np.testing.assert_array_equal(out[:, 0], t)  # times written back exactly


def test_lugre_parameters_from_set(ehctl, tmp_path):
    _, out = run_model(ehctl, tmp_path, "lugre", [0.0, 1e-3], [0.01, 0.01],
                       "--set", "friction.lugre.positive.sigma1=0",
                       "--set", "friction.lugre.positive.sigma2=100")
    assert out[0, 2] == pytest.approx(100 * 0.01, rel=1e-14)


def test_four_line_defaults(ehctl, tmp_path):
    _, out = run_model(ehctl, tmp_path, "four-line", [0, 1, 2], [0.0408144, -0.1, 0.02])
    low = 456.037 + (171.6273 - 456.037) * 0.02 / 0.0408144
    np.testing.assert_allclose(out[:, 2], [171.6273, -209.3280, low], rtol=1e-12)
