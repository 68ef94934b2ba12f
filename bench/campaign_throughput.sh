#!/usr/bin/env bash
# Throughput of `ehctl campaign` on the local pool: runs the example 2001-run EHB
# campaign (examples/campaigns/ehb_tolerances.yaml, or SPEC) into a fresh temporary
# directory and prints the wall time, the CPU time per run and the load average
# before and after (on a shared machine the wall time says little without it).
#   bench/campaign_throughput.sh [BUILD_DIR] [SPEC] [extra ehctl campaign args...]
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"; spec="${2:-$repo/examples/campaigns/ehb_tolerances.yaml}"
shift $(( $# > 2 ? 2 : $# )) || true
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
export EHCTL_PYTHON="${EHCTL_PYTHON:-$repo/.venv/bin/python}"
echo "cores $(nproc); load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
TIMEFORMAT='wall %R s, user %U s, sys %S s (the whole command: spec check, runs, report, plots)'
{ time "$build/src/ehctl" campaign "$spec" --out "$out" "$@" 2> "$out/stderr.log"; } 2>&1
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
grep '^campaign: ran' "$out/stderr.log"
"$EHCTL_PYTHON" - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"runs {s['runs']}, status {s['status']}, executor: {s['execution']['executor']}")
PY
