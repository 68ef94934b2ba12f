"""Processor-in-the-loop (issue 15): `ehctl hil --controller pil` runs plant_node,
pil_adapter and QEMU (mps2-an386, the ehb_smc image) as three processes; in lockstep
the metrics equal `ehctl sim --scalar float` to every digit. The images are built by
the host build when arm-none-eabi-gcc is installed (<build>/ecu_m4f); a missing image
is a failure, not a skip."""
import os
from pathlib import Path

import pytest

from conftest import BUILD, read_json
from test_hil_processes import metric_lines

ECU_DIR = Path(os.environ.get("EHCTL_ECU_DIR", BUILD / "ecu_m4f"))


@pytest.fixture
def images():
    elf = ECU_DIR / "ehb_smc.elf"
    assert elf.exists(), f"{elf} not built (install gcc-arm-none-eabi, rebuild; README 'ECU image')"
    return ECU_DIR


def test_pil_lockstep_ehb_pedal_equals_sim_float(ehctl, tmp_path, images):
    hil = ehctl("hil", "--scenario", "ehb-pedal", "--mode", "lockstep", "--controller", "pil",
                "--summary", tmp_path / "pil.json", env={**os.environ, "EHCTL_ECU_DIR": str(images)},
                timeout=300)
    assert hil.returncode == 0, hil.stderr
    sim = ehctl("sim", "ehb-pedal", "--scalar", "float", "--json", tmp_path / "sim.json")
    assert sim.returncode == 0, sim.stderr
    assert metric_lines(hil.stdout) == metric_lines(sim.stdout)
    h, s = read_json(tmp_path / "pil.json"), read_json(tmp_path / "sim.json")
    assert h["metrics"] == s["metrics"]  # the JSON numbers, all 17 digits
    assert h["ticks"] == 4500 and h["deadline_misses"] == 0 and h["rejected_messages"] == 0
    pil = h["pil"]
    assert pil["image"] == "ehb_smc.elf"
    # the image's boot loop of 40 000 instructions took 1000 SysTick counts: -icount works
    assert pil["instructions_per_systick_count"] == 40.0
    steps = pil["step_instructions"]
    assert steps["count"] == 4500
    assert 100 < steps["mean"] <= steps["max"] <= 10000  # issue 15: <= 10 000 per step
    assert pil["link_crc_errors"] == 0
    assert 0 < pil["stack_used_bytes"] <= 2048


def test_pil_refuses_an_image_built_from_other_parameters(ehctl, images):
    hil = ehctl("hil", "--scenario", "ehb-pedal", "--mode", "lockstep", "--controller", "pil",
                "--set", "controller.pedal.lambda=16",
                env={**os.environ, "EHCTL_ECU_DIR": str(images)})
    assert hil.returncode == 1, hil.stderr  # the adapter exits 2, hil reports its failure
    assert "built from other parameters" in hil.stderr


def test_pil_refuses_another_compensation(ehctl):
    hil = ehctl("hil", "--scenario", "ehb-pedal", "--controller", "pil", "--friction-comp", "off")
    assert hil.returncode == 2
    assert "--friction-comp on" in hil.stderr


def test_pil_lockstep_ehs_fuzzy_image_runs_beside_sim_float(ehctl, tmp_path):
    """The fuzzy image (its modules from the calibration's tables, 2 KB of stack) over the
    whole ehs-sine run. Not equal to the host to every digit: from tick 28 newlib's expf
    in the steady LuGre estimate is one ulp off glibc's (README, "ECU image"), and the
    stick-slip loop amplifies that; the metrics stay within 2 %."""
    elf = ECU_DIR / "ehs_fuzzy.elf"
    assert elf.exists(), f"{elf} not built (install gcc-arm-none-eabi, rebuild; README 'ECU image')"
    hil = ehctl("hil", "--scenario", "ehs-sine", "--mode", "lockstep", "--controller", "pil",
                "--summary", tmp_path / "pil.json", env={**os.environ, "EHCTL_ECU_DIR": str(ECU_DIR)},
                timeout=600)
    assert hil.returncode == 0, hil.stderr
    sim = ehctl("sim", "ehs-sine", "--scalar", "float", "--controller", "fuzzy",
                "--friction-comp", "steady", "--json", tmp_path / "sim.json")
    assert sim.returncode == 0, sim.stderr
    h, s = read_json(tmp_path / "pil.json"), read_json(tmp_path / "sim.json")
    assert h["ticks"] == 12001 and h["deadline_misses"] == 0 and h["rejected_messages"] == 0
    pil = h["pil"]
    assert pil["image"] == "ehs_fuzzy.elf" and pil["link_crc_errors"] == 0
    steps = pil["step_instructions"]
    assert steps["count"] == 12001
    assert 100 < steps["mean"] <= steps["max"] <= 10000
    assert 0 < pil["stack_used_bytes"] <= 2048  # the image's whole stack
    for key, value in s["metrics"].items():
        assert h["metrics"][key] == pytest.approx(value, rel=0.02), key
