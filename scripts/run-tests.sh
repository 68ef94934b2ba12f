#!/usr/bin/env bash
# Install what is missing, configure (Release, Ninja), build everything (library
# tests, tool, examples, benchmarks: built, not run), then run ctest and every pytest
# suite. Prints totals; exits non-zero if anything failed. The build includes the
# Cortex-M4F ECU images (build/ecu_m4f, cross-built when arm-none-eabi-gcc is installed,
# which install-deps.sh does); ctest checks them (ecu_image_check) and the bridge suite
# runs them under QEMU (test_pil.py: PIL lockstep of ehb-pedal).
#
# Environment: EHCTL_BUILD_DIR (default <repo>/build), EHCTL_JOBS (default 2),
# EHCTL_SKIP_DEPS=1 to skip scripts/install-deps.sh, EHCTL_CMAKE_ARGS (extra
# configure arguments, word-split), EHCTL_SANITIZERS=0 to skip the sanitizer build
# and fuzzing (scripts/run-sanitizers.sh, on by default: CI runs it),
# EHCTL_SANITIZE_FUZZ_S (seconds per fuzz harness, default 60). The fuzz lane runs
# at the idle CPU class beside the bridge suite (see below).
set -uo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
build_dir="${EHCTL_BUILD_DIR:-$repo_root/build}"
jobs="${EHCTL_JOBS:-2}"
venv="${EHCTL_VENV:-$repo_root/.venv}"
start_s=$SECONDS

log() { printf '\n[tests] %s\n' "$*"; }
die() { printf '\n[tests] FAILED: %s\n' "$*" >&2; exit 1; }

if [ "${EHCTL_SKIP_DEPS:-0}" != 1 ]; then
  log "dependencies"
  bash scripts/install-deps.sh || die "scripts/install-deps.sh"
fi
deps_s=$((SECONDS - start_s))

# A build dir made by another generator cannot be reused; start it afresh.
if [ -f "$build_dir/CMakeCache.txt" ] &&
   ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$build_dir/CMakeCache.txt"; then
  log "$build_dir was configured with another generator: clearing its CMake cache"
  rm -rf "$build_dir/CMakeCache.txt" "$build_dir/CMakeFiles"
fi

log "configure $build_dir (Release, Ninja)"
# shellcheck disable=SC2086
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DEHCTL_BUILD_TESTS=ON -DEHCTL_BUILD_TOOLS=ON -DEHCTL_BUILD_BENCH=ON \
  -DEHCTL_BUILD_EXAMPLES=ON ${EHCTL_CMAKE_ARGS:-} || die "cmake configure"

log "build (-j$jobs)"
cmake --build "$build_dir" -j "$jobs" || die "build"
build_s=$((SECONDS - start_s - deps_s))

# ---- ctest ------------------------------------------------------------------
log "ctest"
ctest_log="$build_dir/ctest-output.txt"
(cd "$build_dir" && ctest --output-on-failure -j "$jobs") 2>&1 | tee "$ctest_log"
ctest_rc=${PIPESTATUS[0]}
ctest_summary="$(grep -E '[0-9]+% tests passed' "$ctest_log" | tail -n1)"
[ -n "$ctest_summary" ] || ctest_summary="no summary (ctest exit $ctest_rc)"

# ---- pytest suites ------------------------------------------------------------
# A suite is a directory holding test_*.py / *_test.py files: each top-level folder
# under test/ that has any, and bridge/python. A suite directory without test files
# is reported and skipped; with test files, "no tests collected" (exit 5) is a failure.
ehctl_bin="$build_dir/src/ehctl"
export EHCTL_BIN="${EHCTL_BIN:-$ehctl_bin}"
export EHCTL_BUILD_DIR="$build_dir"
export EHCTL_REPO_ROOT="$repo_root"
export MPLBACKEND=Agg
export EHCTL_PYTHON="${EHCTL_PYTHON:-$venv/bin/python}"  # ehctl reproduce draws its plots with it

has_tests() { [ -n "$(find "$1" \( -name 'test_*.py' -o -name '*_test.py' \) -print -quit 2>/dev/null)" ]; }

suites=()
for dir in test/*/ bridge/python/; do
  dir="${dir%/}"
  [ -d "$dir" ] || continue
  if has_tests "$dir"; then
    suites+=("$dir")
  elif [ "$dir" = test/cli ] || [ "$dir" = bridge/python ]; then
    printf '[tests] %s: no test files yet, skipped\n' "$dir"
  fi
done

pytest_failed=0
pytest_lines=()
run_suite() {
  local suite="$1" name="${1//\//_}" xml rc counts status parallel
  xml="$build_dir/pytest-$name.xml"
  log "pytest $suite (EHCTL_BIN=$EHCTL_BIN)"
  rm -f "$xml"
  # test/cli is mostly single-threaded ehctl runs: one worker per job, whole files per
  # worker (their module fixtures run once), longest files first (test/cli/conftest.py).
  parallel=()
  [ "$suite" = test/cli ] && [ "$jobs" -gt 1 ] &&
    parallel=(-n "$jobs" --dist loadfile --no-loadscope-reorder)
  "$venv/bin/python" -m pytest "$suite" -q -rfE --junitxml="$xml" -p no:cacheprovider \
    "${parallel[@]+"${parallel[@]}"}"
  rc=$?
  counts="$("$venv/bin/python" - "$xml" <<'PY' 2>/dev/null
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
tot = {k: sum(int(s.get(k, 0)) for s in suites) for k in ("tests", "failures", "errors", "skipped")}
passed = tot["tests"] - tot["failures"] - tot["errors"] - tot["skipped"]
print(f'{passed} passed, {tot["failures"]} failed, {tot["errors"]} errors, {tot["skipped"]} skipped')
PY
)"
  [ -n "$counts" ] || counts="no report"
  if [ "$rc" -eq 0 ]; then
    status=ok
  else
    status="FAILED (pytest exit $rc$([ "$rc" -eq 5 ] && echo ': no tests collected'))"
    pytest_failed=1
  fi
  pytest_lines+=("$(printf '  %-24s %-48s %s' "pytest $suite" "$counts" "$status")")
}

# ---- sanitizers and fuzzing ------------------------------------------------------
# ASan + UBSan build in its own folder (scripts/run-sanitizers.sh). Its fuzz lane (each
# harness for EHCTL_SANITIZE_FUZZ_S, default 60, s on one core) runs at the idle CPU
# class during the bridge suite, which is mostly waiting on its 1 kHz ticks (about 0.8
# of a core): the realtime nodes (SCHED_FIFO) and the tests' own processes preempt it.
# Then the library tests and the CLI's bad-input cases on that build, beside the rest
# of the fuzz lane (back at the normal class).
# EHCTL_SANITIZERS=0 skips all of it.
sanitize=0
[ "${EHCTL_SANITIZERS:-1}" = 1 ] && [ "${EHCTL_SKIP_SANITIZERS:-0}" != 1 ] && sanitize=1
export EHCTL_JOBS="$jobs" EHCTL_VENV="$venv"
export EHCTL_SANITIZE_BUILD_DIR="${EHCTL_SANITIZE_BUILD_DIR:-$repo_root/build-sanitize}"
sanitize_status="skipped (EHCTL_SANITIZERS=0)"
sanitize_rc=0
fuzz_pid=""
idle=()
chrt -i 0 true 2>/dev/null && idle=(chrt -i 0)

for suite in "${suites[@]}"; do
  [ "$suite" = bridge/python ] && continue
  run_suite "$suite"
done
if [ "$sanitize" = 1 ]; then
  log "sanitizers (ASan + UBSan): build"
  if bash scripts/run-sanitizers.sh build; then
    log "sanitizers: fuzz lane at the idle CPU class beside the bridge suite"
    # Its own session, so that its processes can be found and raised afterwards. With
    # the kernel's session autogroups a class or nice value only ranks tasks within
    # their session, so the session itself is lowered too, from inside it once setsid
    # has made it: an `echo 19 >/proc/$!/autogroup` from here ran before the child's
    # setsid() in 20 of 20 tries, lowering this script's session (the test suites)
    # instead, and the fuzz lane, at nice 0, then took a CPU from the bridge suite.
    setsid bash -c 'echo 19 >/proc/self/autogroup 2>/dev/null; exec "$@"' fuzz-lane \
      "${idle[@]+"${idle[@]}"}" bash scripts/run-sanitizers.sh fuzz &
    fuzz_pid=$!
  else
    sanitize_rc=1
  fi
fi
for suite in "${suites[@]}"; do
  [ "$suite" = bridge/python ] && run_suite "$suite"
done
if [ "$sanitize" = 1 ]; then
  if [ -n "$fuzz_pid" ]; then  # the sanitizer build succeeded
    # What is left of the fuzz lane shares the CPUs with the tests from here on (at
    # the idle class it would only start once they are done).
    for stat in /proc/[0-9]*/stat; do
      read -r pid _ _ _ _ session _ <"$stat" 2>/dev/null || continue
      [ "$session" = "$fuzz_pid" ] && chrt -a -o -p 0 "$pid" >/dev/null 2>&1
    done
    echo 0 >"/proc/$fuzz_pid/autogroup" 2>/dev/null || true
    log "sanitizers: library tests and CLI bad-input cases"
    bash scripts/run-sanitizers.sh tests || sanitize_rc=1
    wait "$fuzz_pid" || sanitize_rc=1
  fi
  sanitize_status="$([ "$sanitize_rc" -eq 0 ] && echo ok || echo "FAILED")"
fi

# ---- totals -------------------------------------------------------------------
total_s=$((SECONDS - start_s))
printf '\n==================== ehctl test totals ====================\n'
printf '  %-24s %-48s %s\n' "ctest" "$ctest_summary" "$([ "$ctest_rc" -eq 0 ] && echo ok || echo "FAILED (exit $ctest_rc)")"
if [ "$ctest_rc" -ne 0 ]; then
  sed -n '/The following tests FAILED:/,$p' "$ctest_log" | sed -n '2,$p' | grep -E '^\s+[0-9]+ - ' | sed -E 's/^\s+/      /'
fi
for line in "${pytest_lines[@]+"${pytest_lines[@]}"}"; do printf '%s\n' "$line"; done
[ "${#suites[@]}" -gt 0 ] || printf '  %-24s %s\n' "pytest" "no suites with test files"
printf '  %-24s %-48s %s\n' "sanitizers + fuzzing" "scripts/run-sanitizers.sh" "$sanitize_status"
printf '  time: deps %ds, configure+build %ds, total %ds\n' "$deps_s" "$build_s" "$total_s"
if [ "$ctest_rc" -ne 0 ] || [ "$pytest_failed" -ne 0 ] || [ "$sanitize_rc" -ne 0 ]; then
  printf '  RESULT: FAILED\n'
  exit 1
fi
printf '  RESULT: all passed\n'
