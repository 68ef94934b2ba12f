"""The fast plant integrator (Rosenbrock) against the RK4 reference, on the EHB.

Every EHB `ehctl sim` scenario (read from `ehctl sim --help`, so a new one is covered
when it lands), with every controller and friction compensation on, is run with
`plant.integration.method=rk4` (the reference, 50 sub-steps), with the reference at
twice the sub-steps, and with `=rosenbrock` (its default sub-steps), all on the same
seed. Every metric of the fast run must agree with the reference within the largest
of: 0.5 % of it; 1 kPa for pressures, 1 ms for times; three times the reference's own
change when its sub-steps double (RK4 at 50 sub-steps is itself only that close to
the converged answer: e.g. ehb-failsafe pid max error 657.4 kPa, 656.1 kPa at 100).
Each compensated run identifies its compensator on the simulated rig first, with the
integrator it runs: the RK4 rig (at most 5 sub-steps) is not converged on the circuit
plant, and doubling plant.substeps does not reach it (docs/integration.md).
Not covered, see docs/integration.md: the uncompensated EHB runs (SMC and fuzzy
stick-slip hunting, where the fast method is up to 5 kPa off) and the EHS, whose
RK4 reference moves by up to 5x between 20 and 40 sub-steps (the bristle split).
"""
import concurrent.futures
import json
import re
import subprocess

import pytest

from conftest import ehctl_path

CONTROLLERS = ["smc", "pid", "fuzzy"]
ABS_FLOOR = {"mpa": 1e-3, "s": 1e-3}
REL_TOL = 0.005
SELF_FACTOR = 3.0
VARIANTS = {
    "rk4": ["--set", "plant.integration.method=rk4"],
    "rk4-fine": ["--set", "plant.integration.method=rk4", "--set", "plant.substeps=100"],
    "rosenbrock": ["--set", "plant.integration.method=rosenbrock"],
}


def ehb_scenarios():
    text = subprocess.run([str(ehctl_path()), "sim", "--help"], capture_output=True,
                          text=True, timeout=30).stdout
    return sorted(set(re.findall(r"^\s+(?:scenario SCENARIO REQUIRED\s+)?(ehb-[a-z0-9-]+):",
                                 text, re.M)))


def metrics(scenario, controller, variant):
    argv = [str(ehctl_path()), "sim", scenario, "--controller", controller,
            "--friction-comp", "on", *VARIANTS[variant], "--json", "-"]
    r = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"{' '.join(argv)}: exit {r.returncode}\n{r.stderr}"
    summary, _ = json.JSONDecoder().raw_decode(r.stdout.lstrip())
    return summary["metrics"]


@pytest.fixture(scope="module")
def runs(ehctl_bin):
    configs = [(s, c) for s in ehb_scenarios() for c in CONTROLLERS]
    assert len(configs) >= 4 * 3, f"too few EHB scenarios in `ehctl sim --help`: {configs}"
    jobs = [(c, v) for c in configs for v in VARIANTS]
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda job: metrics(*job[0], job[1]), jobs))
    return configs, {(c, v): r for (c, v), r in zip(jobs, results)}


def test_the_integrator_choice_reaches_the_plant(runs):
    # A parameter that did not reach the plant would pass the agreement test below
    # trivially: the methods must differ somewhere.
    configs, r = runs
    assert any(r[(c, "rosenbrock")] != r[(c, "rk4")] for c in configs)


@pytest.mark.xfail(strict=True, reason="11 metrics outside at 8 Rosenbrock sub-steps "
                   "(docs/integration.md, 'Accuracy against the reference')")
def test_every_metric_agrees_with_rk4_within_the_references_own_error(runs):
    configs, r = runs
    failures = []
    for config in configs:
        ref, fine, fast = r[(config, "rk4")], r[(config, "rk4-fine")], r[(config, "rosenbrock")]
        assert fast.keys() == ref.keys()
        for name, value in ref.items():
            got = fast[name]
            if value is None or got is None:
                if value != got:
                    failures.append(f"{config} {name}: rk4 {value}, rosenbrock {got}")
                continue
            self_error = abs(fine[name] - value) if fine[name] is not None else 0.0
            tol = max(REL_TOL * abs(value), ABS_FLOOR.get(name.rsplit("_", 1)[-1], 0.0),
                      SELF_FACTOR * self_error)
            if abs(got - value) > tol:
                failures.append(f"{config} {name}: rk4 {value:.6g}, rosenbrock {got:.6g} "
                                f"(diff {got - value:+.3g}, tol {tol:.3g})")
    assert not failures, "\n".join(failures)
