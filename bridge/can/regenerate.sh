#!/usr/bin/env bash
# Regenerate bridge/can/generated/ehb.{h,c} from bridge/can/ehb.dbc with cantools
# (the version pinned in scripts/install-deps.sh). Usage: bridge/can/regenerate.sh [OUT_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="${1:-$here/generated}"
cantools="${CANTOOLS:-$here/../../.venv/bin/cantools}"
mkdir -p "$out"
"$cantools" generate_c_source --use-round --database-name ehb -o "$out" "$here/ehb.dbc" >/dev/null
