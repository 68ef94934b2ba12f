#!/usr/bin/env bash
# The sanitizer job of CI: an AddressSanitizer + UndefinedBehaviorSanitizer build
# (clang, every report fatal) of the library tests, the ehctl tool and the libFuzzer
# harnesses, in its own build folder; then
#   1. the library GoogleTest suites,
#   2. the CLI suite's bad-input cases (test/cli: test_errors.py, test_bounded_input.py,
#      test_outputs.py, test_metrics_finite.py and every test named bad/invalid/
#      reject/malformed/unknown) against the sanitizer ehctl,
#   3. every fuzz harness for EHCTL_SANITIZE_FUZZ_S seconds (default 60; 0 skips),
#      one after another on one core WHILE 1 and 2 run on the other (the job's wall
#      time is the build plus the longer of the two lanes, not their sum).
# Sanitizer reports go to files (log_path), so a report is caught even where the test
# expected a failing exit status: the job passes only with zero report files.
# The build is -O1 with line tables only (-g1): a sanitizer build's usual level, enough
# for symbolised reports, and cheaper to compile than -O2 -g. Each phase's wall time
# is printed at the end ([sanitize] phases: ...).
#
# Environment: EHCTL_SANITIZE_BUILD_DIR (default <repo>/build-sanitize), EHCTL_JOBS
# (default 2), EHCTL_SANITIZE_CXX (default clang++-14), EHCTL_SANITIZE_BUILD_ONLY=1.
set -uo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
build_dir="${EHCTL_SANITIZE_BUILD_DIR:-$repo_root/build-sanitize}"
jobs="${EHCTL_JOBS:-2}"
cxx="${EHCTL_SANITIZE_CXX:-clang++-14}"
cc="${cxx/clang++/clang}"
venv="${EHCTL_VENV:-$repo_root/.venv}"
fuzz_s="${EHCTL_SANITIZE_FUZZ_S:-60}"

log() { printf '\n[sanitize] %s\n' "$*"; }
die() { printf '\n[sanitize] FAILED: %s\n' "$*" >&2; exit 1; }

command -v "$cxx" >/dev/null || die "$cxx not found (scripts/install-deps.sh installs clang-14)"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)

log "configure $build_dir ($cxx, address,undefined, fuzzers)"
phase_start=$SECONDS
phases=()
phase_done() { phases+=("$1 $((SECONDS - phase_start))s"); phase_start=$SECONDS; }
CC="$cc" CXX="$cxx" cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" \
  -DEHCTL_SANITIZE=address,undefined -DEHCTL_BUILD_FUZZ=ON -DEHCTL_BUILD_TESTS=ON \
  -DEHCTL_BUILD_TOOLS=ON -DEHCTL_BUILD_BRIDGE=ON -DEHCTL_BUILD_BENCH=OFF \
  -DEHCTL_BUILD_EXAMPLES=OFF "${launcher[@]}" >/dev/null || die "cmake configure"
fuzzers=(fuzz_csv fuzz_fis fuzz_params fuzz_lcm_plant fuzz_lcm_controller)
log "build (-j$jobs)"
cmake --build "$build_dir" -j "$jobs" --target ehctl_tests ehctl_cli "${fuzzers[@]}" ||
  die "build"
phase_done build
[ "${EHCTL_SANITIZE_BUILD_ONLY:-0}" = 1 ] && exit 0

reports="$build_dir/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:exitcode=86:detect_leaks=1:log_path=$reports/asan"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:exitcode=87:log_path=$reports/ubsan"
failed=0

# Lane 2: the fuzz harnesses, one at a time, in the background.
fuzz_pid=""
fuzz_lane_start=$SECONDS
if [ "$fuzz_s" != 0 ]; then
  log "fuzz harnesses, ${fuzz_s} s each, one at a time beside the tests"
  # libFuzzer reports on stderr (its log), not to log_path files.
  ASAN_OPTIONS="halt_on_error=1:detect_leaks=1" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
    bash scripts/fuzz.sh "$build_dir" "$fuzz_s" 1 &
  fuzz_pid=$!
fi

# Lane 1: the library tests, then the CLI's bad-input cases.
log "library tests (ehctl_tests)"
"$build_dir/test/ehctl_tests" --gtest_brief=1 || { echo "[sanitize] ehctl_tests failed"; failed=1; }

log "CLI bad-input cases against $build_dir/src/ehctl"
EHCTL_BIN="$build_dir/src/ehctl" EHCTL_BUILD_DIR="$build_dir" EHCTL_REPO_ROOT="$repo_root" \
  EHCTL_TIMEOUT_SCALE=5 MPLBACKEND=Agg "$venv/bin/python" -m pytest test/cli -q -rfE -p no:cacheprovider \
  -k "(test_errors or test_bounded_input or test_outputs or test_metrics_finite or bad or invalid or reject or malformed or unknown)" ||
  { echo "[sanitize] CLI bad-input cases failed"; failed=1; }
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
