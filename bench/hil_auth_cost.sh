#!/usr/bin/env bash
# The cost of authenticated HIL messages on the round trip: `ehctl hil --mode realtime
# --rt` with the run's key (every message stamped with its freshness value and signed
# with a truncated HMAC-SHA-256, every one verified) against the same run with
# --no-auth, interleaved PAIRS times so both see the same machine. Prints each run's
# round-trip p50/p99 and the ratio of the medians. Needs root (network namespaces).
#   bench/hil_auth_cost.sh [BUILD_DIR] [SECONDS] [PAIRS] [extra ehctl hil args...]
set -euo pipefail
build="${1:-build}"; seconds="${2:-5}"; pairs="${3:-3}"; shift $(( $# > 3 ? 3 : $# )) || true
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
for i in $(seq 1 "$pairs"); do
  for mode in auth noauth; do
    flag=(); [ "$mode" = noauth ] && flag=(--no-auth)
    "$build/src/ehctl" hil --scenario ehb-pedal --mode realtime --rt --duration "$seconds" \
      "${flag[@]}" --summary "$dir/$mode-$i.json" "$@" >/dev/null 2>&1
  done
done
python3 - "$dir" "$pairs" <<'PY'
import json, statistics, sys
d, pairs = sys.argv[1], int(sys.argv[2])
runs = {m: [json.load(open(f"{d}/{m}-{i}.json")) for i in range(1, pairs + 1)] for m in ("auth", "noauth")}
med = {}
for m, rs in runs.items():
    for r in rs:
        assert r["authenticated"] == (m == "auth")
        print(f"{m:7s} rtt_us p50 {r['rtt_us']['p50']:.1f} p99 {r['rtt_us']['p99']:.1f}  "
              f"misses {r['deadline_misses']}  rejected {r['rejected_messages']}")
    med[m] = {q: statistics.median(r["rtt_us"][q] for r in rs) for q in ("p50", "p99")}
for q in ("p50", "p99"):
    a, n = med["auth"][q], med["noauth"][q]
    print(f"median {q}: auth {a:.1f} us, no-auth {n:.1f} us, ratio {a / n:.3f} (acceptance: <= 1.10)")
PY
