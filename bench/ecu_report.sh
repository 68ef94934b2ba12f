#!/usr/bin/env bash
# The ECU images' report: flash and RAM per image (arm-none-eabi-size, through
# examples/ecu_m4f/tests/check_image.py), instructions per controller step measured in
# QEMU (-icount shift=0, SysTick read around the step: 40 instructions per count, so
# single readings are ±40), and the PIL lockstep metrics beside the host float run.
#
#   bench/ecu_report.sh [OUT_DIR]        (default out/ecu; needs root for ehctl hil)
#
# Uses EHCTL_BUILD_DIR (default build) with the images in <build>/ecu_m4f (built by
# the host build when arm-none-eabi-gcc is installed). Writes OUT_DIR/report.md and the
# JSON it is made from; prints the report.
set -euo pipefail
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${EHCTL_BUILD_DIR:-$repo_root/build}"
out="${1:-$repo_root/out/ecu}"
ehctl="$build/src/ehctl"
mkdir -p "$out"

python3 "$repo_root/examples/ecu_m4f/tests/check_image.py" "$build/ecu_m4f" --skip-probes \
  --json "$out/images.json" >/dev/null

run() {  # name scenario sim-flags...
  local name=$1 scenario=$2
  shift 2
  EHCTL_ECU_DIR="$build/ecu_m4f" "$ehctl" hil --scenario "$scenario" --mode lockstep \
    --controller pil --summary "$out/$name-pil.json" >/dev/null
  "$ehctl" sim "$scenario" --scalar float "$@" --json "$out/$name-float.json" >/dev/null
}
run ehb ehb-pedal --controller smc --friction-comp on
run ehs ehs-sine --controller fuzzy --friction-comp steady

python3 - "$out" <<'PY'
import json, sys
from pathlib import Path
out = Path(sys.argv[1])
images = {r["image"]: r for r in json.loads((out / "images.json").read_text())["images"]}
rows = []
lines = ["# ECU images (Cortex-M4F, QEMU mps2-an386)", "",
         "| image | flash [B] | RAM [B] (of which stack) | budget flash / RAM | step instructions mean / p99 / max | stack used [B] |",
         "|---|---:|---:|---|---|---:|"]
for name, run in (("ehb_smc", "ehb"), ("ehs_fuzzy", "ehs")):
    r = images[name]
    pil = json.loads((out / f"{run}-pil.json").read_text())["pil"]
    s = pil["step_instructions"]
    b = r["budget"]
    budget = f'{b["flash"]} / {b["ram"] if b["ram"] else "-"}'
    lines.append(f'| {name} | {r["flash"]} | {r["ram"]} ({r["stack"]}) | {budget} | '
                 f'{s["mean"]:.0f} / {s["p99"]:.0f} / {s["max"]:.0f} | {pil["stack_used_bytes"]} |')
lines += ["", "PIL lockstep against the host float controller (`ehctl sim --scalar float`), seed 1:", "",
          "| scenario | metric | PIL (ARM, QEMU) | host float | equal |", "|---|---|---:|---:|---|"]
for run, scenario in (("ehb", "ehb-pedal"), ("ehs", "ehs-sine")):
    p = json.loads((out / f"{run}-pil.json").read_text())["metrics"]
    h = json.loads((out / f"{run}-float.json").read_text())["metrics"]
    for k in sorted(h):
        if h[k] is None:
            continue
        lines.append(f"| {scenario} | {k} | {p[k]:.9g} | {h[k]:.9g} | {'yes' if p[k] == h[k] else 'NO'} |")
text = "\n".join(lines) + "\n"
(out / "report.md").write_text(text)
print(text)
PY
