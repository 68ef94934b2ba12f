#!/usr/bin/env python3
"""Checks the ECU images of a firmware build directory (examples/ecu_m4f):

- flash and RAM against the budgets (arm-none-eabi-size -A: flash = .text + .ARM.exidx
  + .data, RAM = .data + .bss + the main stack);
- no heap and no stdio linked anywhere (arm-none-eabi-nm: malloc, free, _sbrk, printf,
  puts, ... neither defined nor referenced);
- no double precision anywhere in the image, boot and setup included: no libgcc
  soft-double routine (__aeabi_d*, __aeabi_cd*, __aeabi_*2d, __*df2/3, ...) and no
  double libm function (sqrt, pow, exp, __ieee754_pow, ...; the f-suffixed float ones
  are fine) defined or referenced (arm-none-eabi-nm; with --gc-sections whatever is
  linked is reachable from the vector table);
- none of the setup the host computes the calibration with is linked (the Riccati
  iteration, the four-line fit, the fuzzy engine with its rule compiler, partition
  builders, term bounds and general defuzzifier; arm-none-eabi-nm -C);
- no double-precision routine and no indirect call on the per-step path either: the
  call graph from `ecu_controller_step` (arm-none-eabi-objdump -d: bl/b to other
  functions), reported separately;
- the rules bite: `malloc_probe` (calls malloc) must fail to link, `double_probe`
  (a step with double arithmetic) must be caught by the call-graph check and by the
  image-wide one, and `setup_probe` (the EHS controller set up at boot from its
  parameters, as ehs_fuzzy once was: float step, fuzzy engines compiled and centroid
  tables computed in double at boot) by the image-wide double and setup checks.

Prints a JSON report; exits 1 if a check fails.
    check_image.py BUILD_DIR [--json OUT] [--skip-probes]
"""
import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

BUDGETS = {  # bytes
    "ehb_smc": {"flash": 32 * 1024, "ram": 8 * 1024},
    "ehs_fuzzy": {"flash": 48 * 1024, "ram": None},
}
FORBIDDEN_ANYWHERE = re.compile(
    r"^(malloc|free|calloc|realloc|_sbrk|_malloc_r|_free_r|_calloc_r|_realloc_r|"
    r"__wrap_\w+|printf|vprintf|_printf_r|_vfprintf_r|_svfprintf_r|fprintf|sprintf|snprintf|"
    r"puts|fputs|fwrite|_fwrite_r|iprintf|fiprintf|_vfiprintf_r|__assert_func|abort|"
    r"_Znwj|_Znaj|_ZdlPv|_ZdaPv|__cxa_throw|__cxa_allocate_exception)$")
DOUBLE_ROUTINE = re.compile(
    r"^(__aeabi_d\w+|__aeabi_cd\w+|__aeabi_\w+2d|__\w*df[23]|__float\w*df|__fix(uns)?df\w+|"
    r"__extendsfdf2|__truncdfsf2)$")
# newlib's double libm (the float functions carry an f suffix: sqrtf, __ieee754_expf).
DOUBLE_LIBM = re.compile(
    r"^(__ieee754_\w*[^f]|__kernel_\w*[^f]|__fpclassifyd|__isinfd|__isnand|"
    r"(sqrt|cbrt|hypot|pow|exp|exp2|expm1|log|log2|log10|log1p|sin|cos|tan|asin|acos|atan|"
    r"atan2|sinh|cosh|tanh|fmod|remainder|floor|ceil|trunc|round|lround|llround|rint|lrint|"
    r"nearbyint|fabs|ldexp|frexp|modf|scalbn|copysign|nextafter|fma|fmax|fmin))$")
# What the host runs to compute the calibration (demangled names): linked, it would run
# on the ECU instead of the calibration.
SETUP_CODE = re.compile(
    r"steady_state_gain<|fit_four_line|ehctl::control::fuzzy::Engine<|"
    r"ehctl::control::fuzzy::Partition(Centroid|Rules)<[^(]*>::build\(|"
    r"ehctl::control::fuzzy::TermBounds<|ehctl::control::fuzzy::Defuzzifier<|"
    r"ehctl::control::fuzzy::exact_centroid<|::module_params\(")
STEP_ENTRY = "ecu_controller_step"


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def sizes(elf):
    sections = {}
    for line in run(["arm-none-eabi-size", "-A", str(elf)]).splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            sections[parts[0]] = int(parts[1])
    flash = sections.get(".text", 0) + sections.get(".ARM.exidx", 0) + sections.get(".data", 0)
    ram = sections.get(".data", 0) + sections.get(".bss", 0) + sections.get(".stack", 0)
    return {"flash": flash, "ram": ram, "stack": sections.get(".stack", 0),
            "text": sections.get(".text", 0), "data": sections.get(".data", 0),
            "bss": sections.get(".bss", 0)}


def symbols(elf):
    out = set()
    for line in run(["arm-none-eabi-nm", str(elf)]).splitlines():
        parts = line.split()
        if parts:
            out.add(parts[-1])
    return out


def demangled(elf):
    out = set()
    for line in run(["arm-none-eabi-nm", "-C", str(elf)]).splitlines():
        parts = line.split(None, 2)
        if len(parts) == 3:
            out.add(parts[2])
        elif len(parts) == 2:  # undefined: "U name"
            out.add(parts[1])
    return out


def image_doubles(elf):
    """Every double-precision routine the image defines or references."""
    return sorted(s for s in symbols(elf) if DOUBLE_ROUTINE.match(s) or DOUBLE_LIBM.match(s))


def call_graph(elf):
    """{function: set(callees)} and the functions containing an indirect call."""
    graph, indirect, current = {}, set(), None
    head = re.compile(r"^[0-9a-f]+ <([^>]+)>:$")
    call = re.compile(r"\b(bl|blx|b|b\.w|bl\.w|b[a-z]{2}\.w|b[a-z]{2}|cbz|cbnz)\s+.*<([^>+]+)(\+0x[0-9a-f]+)?>")
    for line in run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", str(elf)]).splitlines():
        m = head.match(line)
        if m:
            current = m.group(1)
            graph.setdefault(current, set())
            continue
        if current is None or ":\t" not in line:
            continue
        insn = line.split(":\t", 1)[1].strip()
        if re.match(r"blx\s+r\d+", insn) or re.match(r"bx\s+r(?!14|lr)\d+", insn):
            indirect.add(current)
        m = call.search(insn)
        if m and m.group(2) != current:
            graph[current].add(m.group(2))
    return graph, indirect


def step_path(elf):
    graph, indirect = call_graph(elf)
    if STEP_ENTRY not in graph:
        return None, [], []
    seen, todo = set(), [STEP_ENTRY]
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        todo.extend(graph.get(f, ()))
    doubles = sorted(f for f in seen if DOUBLE_ROUTINE.match(f))
    return sorted(seen), doubles, sorted(seen & indirect)


def check_image(elf, name):
    report = {"image": name, "elf": str(elf), **sizes(elf)}
    problems = []
    budget = BUDGETS.get(name, {})
    for key in ("flash", "ram"):
        if budget.get(key) is not None and report[key] > budget[key]:
            problems.append(f"{key} {report[key]} B > budget {budget[key]} B")
    report["budget"] = budget
    linked = sorted(s for s in symbols(elf) if FORBIDDEN_ANYWHERE.match(s))
    if linked:
        problems.append("heap/stdio/exception symbols linked: " + ", ".join(linked))
    path, doubles, indirect = step_path(elf)
    if path is None:
        problems.append(f"no {STEP_ENTRY} in the image")
        path = []
    if doubles:
        problems.append("double-precision routines on the per-step path: " + ", ".join(doubles))
    if indirect:
        problems.append("indirect calls on the per-step path (not checkable): " + ", ".join(indirect))
    report["step_path_functions"] = len(path)
    report["double_routines_in_image"] = image_doubles(elf)
    if report["double_routines_in_image"]:
        problems.append("double-precision routines in the image: " +
                        ", ".join(report["double_routines_in_image"]))
    report["setup_code_in_image"] = sorted(s for s in demangled(elf) if SETUP_CODE.search(s))
    if report["setup_code_in_image"]:
        problems.append("host-side setup linked: " + "; ".join(report["setup_code_in_image"]))
    report["problems"] = problems
    return report


def build_probe(build, target):
    r = subprocess.run(["cmake", "--build", str(build), "--target", target],
                       capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", type=Path)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--skip-probes", action="store_true")
    a = ap.parse_args()
    reports, ok = [], True
    for name in BUDGETS:
        r = check_image(a.build / f"{name}.elf", name)
        reports.append(r)
        ok = ok and not r["problems"]
    out = {"images": reports}
    if not a.skip_probes:
        rc, text = build_probe(a.build, "malloc_probe")
        probe = {"links": rc == 0, "refused_malloc": "__wrap_malloc" in text}
        if probe["links"] or not probe["refused_malloc"]:
            ok = False
            probe["problem"] = "a program calling malloc linked (or failed for another reason)"
        out["malloc_probe"] = probe
        rc, text = build_probe(a.build, "double_probe")
        if rc != 0:
            ok = False
            out["double_probe"] = {"problem": "did not build: " + text[-2000:]}
        else:
            _, doubles, _ = step_path(a.build / "double_probe.elf")
            anywhere = image_doubles(a.build / "double_probe.elf")
            out["double_probe"] = {"caught": doubles, "caught_in_image": anywhere}
            if not doubles or not anywhere:
                ok = False
                out["double_probe"]["problem"] = "double arithmetic on the step path went unseen"
        rc, text = build_probe(a.build, "setup_probe")
        if rc != 0:
            ok = False
            out["setup_probe"] = {"problem": "did not build: " + text[-2000:]}
        else:
            elf = a.build / "setup_probe.elf"
            _, step_doubles, _ = step_path(elf)
            probe = {"step_path_doubles": step_doubles, "caught_in_image": image_doubles(elf),
                     "setup_code": sorted(s for s in demangled(elf) if SETUP_CODE.search(s))}
            if not probe["caught_in_image"] or not probe["setup_code"]:
                ok = False
                probe["problem"] = "double setup at boot went unseen"
            out["setup_probe"] = probe
    out["ok"] = ok
    text = json.dumps(out, indent=2)
    print(text)
    if a.json:
        a.json.write_text(text + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
