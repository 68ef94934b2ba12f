#!/usr/bin/env bash
# Wall time and peak memory of `ehctl identify four-line` against the number of rows
# (the fit must stay O(N log N): 2 million rows in well under 10 s).
#
#   bench/identify_scaling.sh [EHCTL] [ROWS...]     (default build/src/ehctl; 32000 2000000)
set -euo pipefail
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ehctl="${1:-$repo_root/build/src/ehctl}"
shift || true
rows=("$@")
[ "${#rows[@]}" -gt 0 ] || rows=(32000 2000000)
python="${EHCTL_PYTHON:-$repo_root/.venv/bin/python}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for n in "${rows[@]}"; do
  "$python" - "$n" "$work/in.csv" <<'PY'
import sys
import numpy as np
n, path = int(sys.argv[1]), sys.argv[2]
rng = np.random.default_rng(1)
v = rng.uniform(0.001, 0.2, n) * np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
s = np.abs(v)
mag = np.where(s < 0.02, 60 - 1000 * s, 40 + 100 * (s - 0.02)) + rng.normal(0, 0.5, n)
np.savetxt(path, np.column_stack([v, np.sign(v) * mag]), delimiter=",", header="v,F",
           comments="", fmt="%.17g")
PY
  /usr/bin/time -f "%e %U %S %M" -o "$work/time" "$ehctl" identify four-line --data "$work/in.csv" >/dev/null
  read -r wall user sys kb <"$work/time"
  # CPU time too: on a shared machine the wall time also counts the others' load
  printf 'identify four-line: %8d rows  %6.2f s wall  %6.2f s CPU  peak %5d MB  (load %s)\n' \
    "$n" "$wall" "$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')" "$((kb / 1024))" "$(cut -d' ' -f1 /proc/loadavg)"
done
