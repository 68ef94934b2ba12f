#!/usr/bin/env bash
# Run every libFuzzer harness of test/fuzz on its seed corpus for a time budget each.
#
#   scripts/fuzz.sh BUILD_DIR [SECONDS_EACH] [JOBS]
#
# BUILD_DIR was configured with -DEHCTL_BUILD_FUZZ=ON (clang; scripts/run-sanitizers.sh
# does it). Each harness starts from test/fuzz/corpus/<name>/ (read only: new inputs go
# to a scratch corpus in BUILD_DIR/fuzz-corpus/<name>/, kept between runs) and stops at
# the first crash, leak, sanitizer report or timeout (artifacts in BUILD_DIR/fuzz-artifacts/).
# Runs JOBS harnesses at a time (default 2). Exits non-zero if any harness found something.
# Environment: EHCTL_FUZZ_RUNS=N stops each harness after N executions instead of the
# time budget (scripts/fuzz-long.sh); EHCTL_FUZZ_TIMEOUT_S (default 25) is how long one
# input may run before it counts as a hang. The slowest harness takes milliseconds per
# input; the margin is for a lane at the idle CPU class (run-tests.sh), which a busy
# host may not schedule for seconds: libFuzzer's timeout is wall-clock time.
# EHCTL_FUZZ_HARNESSES="fuzz_csv fuzz_fis" runs only those, in that order.
set -uo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:?usage: scripts/fuzz.sh BUILD_DIR [SECONDS_EACH] [JOBS]}"
seconds="${2:-60}"
jobs="${3:-2}"
harnesses=(fuzz_csv fuzz_fis fuzz_params fuzz_lcm_plant fuzz_lcm_controller)
if [ -n "${EHCTL_FUZZ_HARNESSES:-}" ]; then
  read -r -a harnesses <<<"$EHCTL_FUZZ_HARNESSES"
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"

run_one() {
  local name="$1" bin="$build_dir/test/fuzz/$1"
  local seeds="$repo_root/test/fuzz/corpus/$name" scratch="$build_dir/fuzz-corpus/$name"
  local artifacts="$build_dir/fuzz-artifacts/$name/" log="$build_dir/fuzz-$name.log"
  mkdir -p "$scratch" "$artifacts"
  local budget=(-max_total_time="$seconds")
  [ -n "${EHCTL_FUZZ_RUNS:-}" ] && budget=(-runs="$EHCTL_FUZZ_RUNS")
  "$bin" "${budget[@]}" -timeout="${EHCTL_FUZZ_TIMEOUT_S:-25}" -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$artifacts" "$scratch" "$seeds" >"$log" 2>&1
  local rc=$?
  local execs
  execs="$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')"
  if [ "$rc" -eq 0 ]; then
    printf '[fuzz] %-22s ok: %s executions, 0 crashes\n' "$name" "${execs:-?}"
  else
    printf '[fuzz] %-22s FAILED (exit %d) after %s executions; log %s\n' "$name" "$rc" "${execs:-?}" "$log"
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$log" | head -n 8 | sed 's/^/         /'
  fi
  return "$rc"
}

for name in "${harnesses[@]}"; do
  [ -x "$build_dir/test/fuzz/$name" ] || { echo "[fuzz] $name: not built in $build_dir" >&2; exit 1; }
done

failed=0
pids=()
names=()
for name in "${harnesses[@]}"; do
  run_one "$name" &
  pids+=($!)
  names+=("$name")
  if [ "${#pids[@]}" -ge "$jobs" ]; then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
    names=("${names[@]:1}")
  fi
done
for pid in "${pids[@]+"${pids[@]}"}"; do wait "$pid" || failed=1; done
exit "$failed"
