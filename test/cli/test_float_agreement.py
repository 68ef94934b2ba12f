"""The EHB controller on float (as on paper A's DSP) against double (issue 3).

Both runs share the double plant and the DAQ's noise sequence; only the
controller's arithmetic differs. With a DAQ that hardly quantises every metric
agrees to 1 %. With the rig's 12-bit DAQ a 1e-7 difference of the plant state
eventually flips one ADC code, so metrics of the holds (a few kPa, below one
6.1 kPa pressure LSB) become two realisations of the same noise-level process;
the transient figures still agree to 1 %. `ehctl reproduce ehb` tabulates both,
beside the double run's own sensitivity to a 2^-23 change of a plant parameter.
"""
import json

import pytest

FINE_DAQ = [
    "--set", "sensors.pressure_bits=24",
    "--set", "sensors.pedal_bits=24",
    "--set", f"sensors.encoder_counts_per_rev={1 << 24}",
]
PRESSURE_LSB_MPA = 25.0 / 4096  # 12-bit ADC over 25 MPa (`ehctl params ehb`)
HOLD_FLOOR_MPA = 1e-4


def metrics(ehctl, scenario, scalar, seed, extra=()):
    r = ehctl("sim", scenario, "--scalar", scalar, "--seed", seed, *extra, "--json", "-")
    assert r.returncode == 0, r.stderr
    summary, _ = json.JSONDecoder().raw_decode(r.stdout)
    assert summary["scalar"] == scalar
    return summary["metrics"]


def relative(a, b):
    return abs(b - a) / abs(a)


@pytest.mark.parametrize("scenario", ["ehb-rect", "ehb-step", "ehb-pedal"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_float_matches_double_to_one_percent_without_adc_quantisation(ehctl, scenario, seed):
    d = metrics(ehctl, scenario, "double", seed, FINE_DAQ)
    f = metrics(ehctl, scenario, "float", seed, FINE_DAQ)
    checked = 0
    for key, a in d.items():
        if a is None:
            assert f[key] is None, key
            continue
        if a == 0:
            assert abs(f[key]) < 1e-3, key  # no overshoot in one, < 1 kPa in the other
            continue
        # A hold's steady error is a stick-slip limit cycle of about 1 kPa; rounding the
        # controller to float moves it by tens of Pa (0.1 kPa = 0.016 pressure LSB).
        floor = HOLD_FLOOR_MPA / abs(a) if key.endswith("_mpa") else 0.0
        assert relative(a, f[key]) <= max(0.01, floor), (key, a, f[key])
        checked += 1
    assert checked >= 3


@pytest.mark.parametrize("scenario", ["ehb-rect", "ehb-step", "ehb-pedal"])
def test_float_matches_double_on_the_transients_with_the_rigs_daq(ehctl, scenario):
    d = metrics(ehctl, scenario, "double", 1)
    f = metrics(ehctl, scenario, "float", 1)
    transient = ["max_abs_error_mpa", "rmse_total_mpa", "time_to_target_s", "rise_time_10_90_s"]
    if scenario == "ehb-pedal":
        transient.append("rmse_mpa")  # the pedal's reference moves all the time
    for key in transient:
        if d[key] is None:
            continue
        assert relative(d[key], f[key]) <= 0.01, (key, d[key], f[key])


def test_hold_metrics_that_may_differ_are_a_few_pressure_lsb(ehctl):
    # The premise of the explanation above: what is left to differ is at the LSB scale.
    # With the searched gains and the Tustin truth it was below one LSB; with the
    # designed gains and the structured friction the ehb-step holds' errors are 8-14 kPa
    # (1.3-2.3 LSB, seed 1), which is still the scale where one flipped ADC code matters.
    for scalar in ("double", "float"):
        m = metrics(ehctl, "ehb-step", scalar, 1)
        assert m["steady_state_error_mpa"] < 3 * PRESSURE_LSB_MPA
        assert m["rmse_mpa"] < 3 * PRESSURE_LSB_MPA
