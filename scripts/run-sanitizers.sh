#!/usr/bin/env bash
# The sanitizer job of CI: an AddressSanitizer + UndefinedBehaviorSanitizer build
# (clang, every report fatal) of the library tests, the ehctl tool and the libFuzzer
# harnesses, in its own build folder; then
#   1. the library GoogleTest suites,
#   2. the CLI suite's bad-input cases (test/cli: test_errors.py, test_bounded_input.py,
#      test_outputs.py, test_metrics_finite.py and every test named bad/invalid/
#      reject/malformed/unknown) against the sanitizer ehctl,
#   3. every fuzz harness for EHCTL_SANITIZE_FUZZ_S seconds (default 60; 0 skips),
#      one after another on one core.
#
#   scripts/run-sanitizers.sh [all|build|tests|fuzz]
#
# all (default): build, then 3 on one core WHILE 1 and 2 run beside it (the wall
# time is the build plus the longer lane). build, tests (1 and 2, on EHCTL_JOBS
# cores), fuzz (3): one part each, for a caller that schedules them (run-tests.sh runs
# the fuzz lane beside the bridge suite).
# Sanitizer reports go to files (log_path), so a report is caught even where the test
# expected a failing exit status: tests pass only with zero report files.
# The build is -O1 with line tables only (-g1): a sanitizer build's usual level, enough
# for symbolised reports, and cheaper to compile than -O2 -g. Each phase's wall time
# is printed at the end ([sanitize] phases: ...).
#
# Environment: EHCTL_SANITIZE_BUILD_DIR (default <repo>/build-sanitize), EHCTL_JOBS
# (default 2), EHCTL_SANITIZE_CXX (default clang++-14).
set -uo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
build_dir="${EHCTL_SANITIZE_BUILD_DIR:-$repo_root/build-sanitize}"
jobs="${EHCTL_JOBS:-2}"
cxx="${EHCTL_SANITIZE_CXX:-clang++-14}"
cc="${cxx/clang++/clang}"
venv="${EHCTL_VENV:-$repo_root/.venv}"
fuzz_s="${EHCTL_SANITIZE_FUZZ_S:-60}"
phase="${1:-all}"
case "$phase" in all|build|tests|fuzz) ;; *) echo "usage: $0 [all|build|tests|fuzz]" >&2; exit 2 ;; esac

log() { printf '\n[sanitize] %s\n' "$*"; }
die() { printf '\n[sanitize] FAILED: %s\n' "$*" >&2; exit 1; }

command -v "$cxx" >/dev/null || die "$cxx not found (scripts/install-deps.sh installs clang-14)"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)

phase_start=$SECONDS
phases=()
phase_done() { phases+=("$1 $((SECONDS - phase_start))s"); phase_start=$SECONDS; }
fuzzers=(fuzz_csv fuzz_fis fuzz_params fuzz_lcm_plant fuzz_lcm_controller)

if [ "$phase" = all ] || [ "$phase" = build ]; then
  log "configure $build_dir ($cxx, address,undefined, fuzzers)"
  CC="$cc" CXX="$cxx" cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" \
    -DEHCTL_SANITIZE=address,undefined -DEHCTL_BUILD_FUZZ=ON -DEHCTL_BUILD_TESTS=ON \
    -DEHCTL_BUILD_TOOLS=ON -DEHCTL_BUILD_BRIDGE=ON -DEHCTL_BUILD_BENCH=OFF \
    -DEHCTL_BUILD_EXAMPLES=OFF "${launcher[@]}" >/dev/null || die "cmake configure"
  log "build (-j$jobs)"
  cmake --build "$build_dir" -j "$jobs" --target ehctl_tests ehctl_cli "${fuzzers[@]}" ||
    die "build"
  phase_done build
  if [ "$phase" = build ]; then
    echo "[sanitize] phases: ${phases[*]}"
    exit 0
  fi
fi

[ -x "$build_dir/test/ehctl_tests" ] && [ -x "$build_dir/src/ehctl" ] ||
  die "$build_dir has no sanitizer build: run \`$0 build\` first"

# The fuzz lane: the harnesses one at a time (libFuzzer reports on stderr, its log,
# not to log_path files).
fuzz_lane() {
  if [ "$fuzz_s" = 0 ]; then
    echo "[sanitize] fuzzing skipped (EHCTL_SANITIZE_FUZZ_S=0)"
    return 0
  fi
  log "fuzz harnesses, ${fuzz_s} s each, one at a time"
  ASAN_OPTIONS="halt_on_error=1:detect_leaks=1" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
    bash scripts/fuzz.sh "$build_dir" "$fuzz_s" 1
}
if [ "$phase" = fuzz ]; then
  fuzz_lane
  rc=$?
  phase_done fuzz-lane
  echo "[sanitize] phases: ${phases[*]}"
  [ "$rc" -eq 0 ] && echo "[sanitize] fuzz lane: 0 crashes" || echo "[sanitize] FAILED: a fuzz harness"
  exit "$rc"
fi

reports="$build_dir/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:exitcode=86:detect_leaks=1:log_path=$reports/asan"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:exitcode=87:log_path=$reports/ubsan"
failed=0

fuzz_pid=""
fuzz_lane_start=$SECONDS
cli_jobs=()
if [ "$phase" = all ]; then
  fuzz_lane &
  fuzz_pid=$!
elif [ "$jobs" -gt 1 ]; then
  cli_jobs=(-n "$jobs")  # no fuzz lane beside: the CLI cases on every core
fi

log "library tests (ehctl_tests), beside the CLI cases; their output follows those"
gtest_log="$build_dir/ehctl_tests-sanitize.log"
"$build_dir/test/ehctl_tests" --gtest_brief=1 >"$gtest_log" 2>&1 &
gtest_pid=$!

log "CLI bad-input cases against $build_dir/src/ehctl"
EHCTL_BIN="$build_dir/src/ehctl" EHCTL_BUILD_DIR="$build_dir" EHCTL_REPO_ROOT="$repo_root" \
  EHCTL_TIMEOUT_SCALE=5 MPLBACKEND=Agg "$venv/bin/python" -m pytest test/cli -q -rfE -p no:cacheprovider \
  "${cli_jobs[@]+"${cli_jobs[@]}"}" \
  -k "(test_errors or test_bounded_input or test_outputs or test_metrics_finite or bad or invalid or reject or malformed or unknown)" ||
  { echo "[sanitize] CLI bad-input cases failed"; failed=1; }
wait "$gtest_pid"
gtest_rc=$?
cat "$gtest_log"
[ "$gtest_rc" -eq 0 ] || { echo "[sanitize] ehctl_tests failed"; failed=1; }
phase_done "gtests+CLI"

if [ -n "$fuzz_pid" ]; then
  wait "$fuzz_pid" || { echo "[sanitize] a fuzz harness failed"; failed=1; }
  phases+=("fuzz-lane $((SECONDS - fuzz_lane_start))s (overlapping)")
  phase_start=$SECONDS
fi
echo "[sanitize] phases: ${phases[*]}"

count="$(find "$reports" -type f | wc -l)"
if [ "$count" -ne 0 ]; then
  echo "[sanitize] $count sanitizer report(s):"
  for f in "$reports"/*; do echo "--- $f"; head -n 30 "$f"; done
  failed=1
fi
[ "$failed" -eq 0 ] && echo "[sanitize] zero sanitizer reports; all passed"
exit "$failed"
