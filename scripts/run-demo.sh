#!/usr/bin/env bash
# The main job: the HIL demo. Install what is missing, build the ehctl tool and the
# LCM bridge (Release, Ninja, into build/), then run `ehctl hil --scenario ehb-pedal`
# (plant_node and controller_node in a private network namespace, realtime, 4.5 s)
# and print its summary (out/demo/hil_summary.json); then the friction demo
# (scripts/friction_demo.py: CSVs and a PNG to out/demo/).
#
# Environment: EHCTL_BUILD_DIR (default <repo>/build), EHCTL_JOBS (default 2),
# EHCTL_SKIP_DEPS=1, EHCTL_DEMO_OUT (default <repo>/out/demo).
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
build_dir="${EHCTL_BUILD_DIR:-$repo_root/build}"
jobs="${EHCTL_JOBS:-2}"
venv="${EHCTL_VENV:-$repo_root/.venv}"
out_dir="${EHCTL_DEMO_OUT:-$repo_root/out/demo}"

log() { printf '\n[demo] %s\n' "$*"; }

if [ "${EHCTL_SKIP_DEPS:-0}" != 1 ]; then
  log "dependencies"
  bash scripts/install-deps.sh
fi

if [ -f "$build_dir/CMakeCache.txt" ] &&
   ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$build_dir/CMakeCache.txt"; then
  log "$build_dir was configured with another generator: clearing its CMake cache"
  rm -rf "$build_dir/CMakeCache.txt" "$build_dir/CMakeFiles"
fi

log "build the ehctl tool in $build_dir"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DEHCTL_BUILD_TOOLS=ON -DEHCTL_BUILD_BRIDGE=ON >/dev/null
cmake --build "$build_dir" -j "$jobs" --target ehctl plant_node controller_node

log "HIL demo: ehctl hil --scenario ehb-pedal --mode realtime -> $out_dir/hil_summary.json"
mkdir -p "$out_dir"
"$build_dir/src/ehctl" hil --scenario ehb-pedal --mode realtime --rt \
  --summary "$out_dir/hil_summary.json"

log "friction demo -> $out_dir"
MPLBACKEND=Agg "$venv/bin/python" scripts/friction_demo.py --ehctl "$build_dir/src/ehctl" --out "$out_dir"
