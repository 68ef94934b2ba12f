#!/usr/bin/env bash
# Build fuzzylite 6 (a source tree given by the user, e.g. a checkout of its v6.0 tag)
# as a static library OUTSIDE this repository, then the comparison benchmark
# bench/fuzzylite_compare.cpp against it, and run it.
#   bench/build_fuzzylite.sh /path/to/fuzzylite-6.0 [/path/to/build-dir]
# Nothing of fuzzylite is committed here (it is GPL-3); the build directory defaults
# to /tmp/ehctl-fuzzylite-build.
set -euo pipefail
src=${1:?usage: $0 FUZZYLITE_SOURCE_DIR [BUILD_DIR]}
build=${2:-/tmp/ehctl-fuzzylite-build}
repo=$(cd "$(dirname "$0")/.." && pwd)
[[ -f "$src/fuzzylite/CMakeLists.txt" ]] || { echo "$src/fuzzylite/CMakeLists.txt not found" >&2; exit 2; }
cmake -S "$src/fuzzylite" -B "$build/fl" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DFL_BUILD_SHARED=OFF -DFL_BUILD_STATIC=ON -DFL_BUILD_TESTS=OFF -DFL_BUILD_BINARY=OFF \
  -DFL_BACKTRACE=OFF -DCMAKE_CXX_FLAGS="-O2 -w" >/dev/null
cmake --build "$build/fl" -j"${JOBS:-2}"
lib=$(find "$build/fl" -name 'libfuzzylite-static*.a' | head -1)
[[ -n "$lib" ]] || { echo "fuzzylite static library not found under $build/fl" >&2; exit 1; }
# fuzzylite's sources include its console's main(): make it weak so ours links.
objcopy -W main "$lib" "$build/libfuzzylite-nomain.a"
lib="$build/libfuzzylite-nomain.a"
eigen=$(pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
g++ -std=c++17 -O2 -DNDEBUG -I"$repo/include" $eigen -I"$src/fuzzylite" \
  "$repo/bench/fuzzylite_compare.cpp" "$lib" -o "$build/fuzzylite_compare"
"$build/fuzzylite_compare"
