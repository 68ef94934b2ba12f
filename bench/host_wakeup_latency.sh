#!/usr/bin/env bash
# The machine's own floor for `ehctl hil --rt` deadline misses: how late this host
# wakes a pinned SCHED_FIFO thread on a 1 kHz absolute-deadline timer, measured
# with cyclictest (rt-tests) set up as the HIL nodes are (priority 80, mlockall, one
# thread pinned to each CPU, /dev/cpu_dma_latency left alone as the nodes leave it).
# No HIL runs beside it. A wakeup more than one period late is a tick that no
# implementation could have met on this host; the summary also gives the hypervisor
# steal over the run from /proc/stat.
#   bench/host_wakeup_latency.sh [SECONDS]       (root; installs rt-tests if missing)
set -euo pipefail
seconds="${1:-60}"
if ! command -v cyclictest >/dev/null; then
  apt-get update -qq && apt-get install -y -qq rt-tests >/dev/null
fi
cpus="$(nproc)"
hist="$(mktemp)"
trap 'rm -f "$hist"' EXIT
stat0="$(head -1 /proc/stat)"
# --laptop: do not hold cpu_dma_latency at 0 (the nodes do not either).
cyclictest --laptop -m -p 80 -i 1000 -D "${seconds}s" -t "$cpus" -a "0-$((cpus - 1))" \
  -q -h 20000 --histfile="$hist" >/dev/null 2>&1
stat1="$(head -1 /proc/stat)"
python3 - "$hist" "$seconds" "$stat0" "$stat1" <<'PY'
import json, os, sys
hist_path, seconds, stat0, stat1 = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4]
rows, maxima, overflows = [], [], []
for line in open(hist_path):
    if line.startswith("# Max Latencies:"):
        maxima = [int(x) for x in line.split(":")[1].split()]
    elif line.startswith("# Histogram Overflows:"):
        overflows = [int(x) for x in line.split(":")[1].split()]
    elif not line.startswith("#") and line.strip():
        rows.append([int(x) for x in line.split()])
cpus = len(rows[0]) - 1
def count_over(us, cpu):  # histogram bins are 1 µs; overflow is beyond the last bin
    return sum(r[cpu + 1] for r in rows if r[0] >= us) + overflows[cpu]
def total(cpu):
    return sum(r[cpu + 1] for r in rows) + overflows[cpu]
a = [int(x) for x in stat0.split()[1:]]; b = [int(x) for x in stat1.split()[1:]]
hz = os.sysconf("SC_CLK_TCK")
cpu_s = (sum(b) - sum(a)) / hz
steal_s = (b[7] - a[7]) / hz
out = {"seconds": seconds, "period_us": 1000, "host": {"cpu_s": cpu_s, "steal_s": steal_s},
       "cpus": []}
for c in range(cpus):
    out["cpus"].append({"cpu": c, "wakeups": total(c), "max_us": maxima[c],
                        "late_over_500us": count_over(500, c),
                        "late_over_1000us": count_over(1000, c)})
for c in out["cpus"]:
    print(f"cpu {c['cpu']}: {c['wakeups']} wakeups, max {c['max_us']} us, "
          f">500 us late {c['late_over_500us']}, >1000 us late {c['late_over_1000us']}")
print(f"host steal {steal_s:.2f} s of {cpu_s:.1f} CPU-s")
print(json.dumps(out))
PY
