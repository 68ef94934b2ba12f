#!/usr/bin/env bash
# The fuzz harnesses for longer than CI does: each for 10 million executions (or
# EHCTL_FUZZ_RUNS), at the lowest CPU priority, one at a time unless JOBS says more.
#
#   scripts/fuzz-long.sh [BUILD_DIR] [JOBS]
#
# BUILD_DIR defaults to build-sanitize (made by scripts/run-sanitizers.sh, which this
# script runs first with EHCTL_SANITIZE_FUZZ_S=0 if the harnesses are not built).
set -uo pipefail
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$repo_root/build-sanitize}"
jobs="${2:-1}"
if [ ! -x "$build_dir/test/fuzz/fuzz_csv" ]; then
  EHCTL_SANITIZE_BUILD_DIR="$build_dir" bash "$repo_root/scripts/run-sanitizers.sh" build || exit 1
fi
export EHCTL_FUZZ_RUNS="${EHCTL_FUZZ_RUNS:-10000000}"
# No allocation stacks in a report (malloc_context_size=0): recording one per malloc was
# a third of fuzz_params' CPU (6000 runs: 5.8 s against 8.0 s). Errors are still
# caught; rerun a saved crash input with the harness for the full report.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=1:malloc_context_size=0}"
# Its own session, lowered as a whole: with the kernel's session autogroups a nice
# value only ranks tasks within their session.
exec setsid --wait bash -c 'echo 19 >/proc/self/autogroup 2>/dev/null; exec nice -n 19 bash "$@"' \
  fuzz-long "$repo_root/scripts/fuzz.sh" "$build_dir" 0 "$jobs"
