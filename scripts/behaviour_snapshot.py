#!/usr/bin/env python3
"""Record, and compare, everything `ehctl` computes for a refactoring check.

    scripts/behaviour_snapshot.py record --ehctl build/src/ehctl --out snap/
    scripts/behaviour_snapshot.py compare snap_before/ snap_after/

`record` runs `ehctl sim` for every scenario x controller x friction compensation x
scalar (JSON summary and CSV trace of each) and `ehctl reproduce ehb|ehs`
(report.md), and writes `manifest.json`: the case list with each output's SHA-256.
`compare` prints every case whose bytes differ and exits 1 if any does (2 if the
case lists differ). A refactoring that must not change behaviour leaves the two
manifests equal.

Two things in the outputs are not behaviour, and are held fixed: where a compensator
came from names the identification cache and says whether the run found it there
("identified" / "cache FILE" for the EHS rig), so every record uses one cache folder
(EHCTL_CACHE_DIR if set, else <tmp>/ehctl-snapshot-cache) and warms it with one EHS
run first; and report.md's "This section took N s" lines (wall time) are left out of
its hash.
"""
import argparse
import concurrent.futures as cf
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

EHB_SCENARIOS = ["ehb-rect", "ehb-step", "ehb-pedal"]
EHB_CONTROLLERS = ["smc", "pid", "fuzzy"]
EHB_COMP = ["on", "off"]
EHS_SCENARIOS = ["ehs-sine", "ehs-square"]
EHS_CONTROLLERS = ["pid", "fuzzy", "smc"]
EHS_COMP = ["none", "steady", "dynamic"]
DCM_SCENARIOS = ["dcm-step"]
DCM_CONTROLLERS = ["cascade"]
DCM_COMP = ["on", "off"]
SCALARS = ["double", "float"]


def sim_cases():
    for scenarios, controllers, comps in ((EHB_SCENARIOS, EHB_CONTROLLERS, EHB_COMP),
                                          (EHS_SCENARIOS, EHS_CONTROLLERS, EHS_COMP),
                                          (DCM_SCENARIOS, DCM_CONTROLLERS, DCM_COMP)):
        for s in scenarios:
            for c in controllers:
                for f in comps:
                    for k in SCALARS:
                        yield f"sim_{s}_{c}_{f}_{k}", ["sim", s, "--controller", c,
                                                       "--friction-comp", f, "--scalar", k]


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def run_sim(ehctl, out, name, args):
    json_path, csv_path = out / f"{name}.json", out / f"{name}.csv"
    r = subprocess.run([ehctl, *args, "--json", str(json_path), "--csv", str(csv_path)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return name, {"exit": r.returncode, "stderr": r.stderr.strip()}
    entry = {"exit": 0, "json": sha256(json_path), "csv": sha256(csv_path)}
    csv_path.unlink()  # traces are large; their hash is what the comparison needs
    return name, entry


def run_reproduce(ehctl, out, which):
    d = out / f"reproduce_{which}"
    r = subprocess.run([ehctl, "reproduce", which, "--out", str(d), "--no-plots"], capture_output=True,
                       text=True)
    if r.returncode != 0:
        return f"reproduce_{which}", {"exit": r.returncode, "stderr": r.stderr.strip()}
    text = (d / "report.md").read_text(encoding="utf-8")
    kept = "".join(l for l in text.splitlines(keepends=True) if "This section took" not in l)
    return f"reproduce_{which}", {"exit": 0,
                                  "report.md": hashlib.sha256(kept.encode()).hexdigest()}


def record(args):
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ehctl = str(Path(args.ehctl).resolve())
    os.environ.setdefault("EHCTL_CACHE_DIR",
                          str(Path(tempfile.gettempdir()) / "ehctl-snapshot-cache"))
    subprocess.run([ehctl, "sim", "ehs-sine", "--json", os.devnull], capture_output=True)
    manifest = {}
    with cf.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_sim, ehctl, out, n, a) for n, a in sim_cases()]
        if not args.no_reproduce:
            futures += [pool.submit(run_reproduce, ehctl, out, w) for w in ("ehb", "ehs")]
        for f in cf.as_completed(futures):
            name, entry = f.result()
            manifest[name] = entry
    (out / "manifest.json").write_text(json.dumps(dict(sorted(manifest.items())), indent=1) + "\n")
    failed = [n for n, e in manifest.items() if e["exit"] != 0]
    print(f"recorded {len(manifest)} cases in {out}" + (f"; {len(failed)} exited non-zero: "
                                                        + ", ".join(failed) if failed else ""))
    return 0


def compare(args):
    a = json.loads((Path(args.before) / "manifest.json").read_text())
    b = json.loads((Path(args.after) / "manifest.json").read_text())
    # A record made with --no-reproduce is compared on the sim cases only (said so).
    for m, other in ((a, b), (b, a)):
        if not any(k.startswith("reproduce_") for k in m):
            for k in [k for k in other if k.startswith("reproduce_")]:
                print(f"not compared: {k} (one record was made with --no-reproduce)")
                other.pop(k)
    if set(a) != set(b):
        print("case lists differ:", sorted(set(a) ^ set(b)))
        return 2
    differing = [n for n in sorted(a) if a[n] != b[n]]
    for n in differing:
        print(f"DIFFERS {n}: {a[n]} -> {b[n]}")
    print(f"{len(a) - len(differing)} of {len(a)} cases byte-identical")
    return 1 if differing else 0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("--ehctl", default=os.environ.get("EHCTL_BIN", "build/src/ehctl"))
    r.add_argument("--out", required=True)
    r.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    r.add_argument("--no-reproduce", action="store_true", help="sim cases only")
    c = sub.add_parser("compare")
    c.add_argument("before")
    c.add_argument("after")
    args = p.parse_args()
    return record(args) if args.cmd == "record" else compare(args)


if __name__ == "__main__":
    sys.exit(main())
