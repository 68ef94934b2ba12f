#!/usr/bin/env bash
# Median cost of one 1 ms plant tick, fast integrator (Rosenbrock) against the RK4
# reference in the same run, for both plants, and the closed-loop real-time factors
# (ehb-pedal, ehs-sine) with each. Prints the load average: on a shared machine the
# wall time says little without it; the CPU-time medians are the figures to quote.
#   bench/plant_tick.sh [BUILD_DIR] [REPETITIONS]
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
reps="${2:-10}"
echo "cores $(nproc); load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for bench in ehb_bench ehs_bench; do
  "$build/bench/$bench" --benchmark_filter='PlantTick|RealTimeFactor' \
    --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
    --benchmark_format=json 2>/dev/null |
    python3 -c '
import json, sys
bench = sys.argv[1]
for b in json.load(sys.stdin)["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    name = b["run_name"]
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
    cpu, wall = b["cpu_time"] * scale, b["real_time"] * scale
    line = f"{bench:10s} {name:42s} median cpu {cpu:10.3f} us, wall {wall:10.3f} us"
    if "real_time_factor" in b:
        # the counter is a rate over CPU time (the Google Benchmark default); over wall time:
        cpu_rtf = b["real_time_factor"]
        wall_rtf = cpu_rtf * b["cpu_time"] / b["real_time"]
        line += f"  real-time factor {cpu_rtf:7.0f}x (cpu), {wall_rtf:7.0f}x (wall)"
    print(line)
' "$bench"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
