#!/usr/bin/env bash
# Side by side in one run: the raw-LCM ping-pong floor (bench/lcm_pingpong, same
# message sizes, 1 kHz) and `ehctl hil --mode realtime`'s round trip, in private
# network namespaces (root). Prints both and the ratios at p50/p99.
#   bench/hil_vs_floor.sh [BUILD_DIR] [SECONDS] [extra ehctl hil args...]
set -euo pipefail
build="${1:-build}"; seconds="${2:-10}"; shift $(( $# > 2 ? 2 : $# )) || true
ns="ehctl-floor-$$"
trap 'ip netns del "$ns" 2>/dev/null || true' EXIT
ip netns add "$ns"
ip -n "$ns" link set lo up
ip -n "$ns" link set lo multicast on
ip -n "$ns" route add 224.0.0.0/4 dev lo
floor="$(ip netns exec "$ns" "$build/bench/lcm_pingpong" --count $((seconds * 1000)) --rt)"
out="$(mktemp)"
"$build/src/ehctl" hil --scenario ehb-pedal --mode realtime --rt --duration "$seconds" \
  --summary "$out" "$@" >/dev/null 2>&1
python3 - "$out" "$floor" <<'PY'
import json, sys
hil = json.load(open(sys.argv[1])); floor = json.loads(sys.argv[2])
h, f = hil["rtt_us"], floor["rtt_us"]
print(f"floor  rtt_us p50 {f['p50']:.1f} p99 {f['p99']:.1f} p999 {f['p999']:.1f} max {f['max']:.1f}")
print(f"bridge rtt_us p50 {h['p50']:.1f} p99 {h['p99']:.1f} p999 {h['p999']:.1f} max {h['max']:.1f}")
print(f"ratio  p50 {h['p50']/f['p50']:.2f}  p99 {h['p99']/f['p99']:.2f}   (acceptance: <= 1.2)")
j = hil["jitter_us"]
print(f"bridge ticks {hil['ticks']} deadline_misses {hil['deadline_misses']} jitter_us p50 {j['p50']:.1f} p99 {j['p99']:.1f} max {j['max']:.1f}")
PY
rm -f "$out"
