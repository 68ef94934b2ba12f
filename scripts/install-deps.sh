#!/usr/bin/env bash
# Install what ehctl needs and is missing, on Debian 12. Used by run-demo.sh and
# run-tests.sh; safe to run again (a second run does no network access).
#
#   1. Debian packages: checked with dpkg-query; `apt-get update` + `apt-get install -y`
#      only when at least one is missing. Needs root (or sudo).
#   2. Python packages: into a virtualenv at <repo>/.venv (works on Debian's
#      externally-managed python and on a pyenv python alike); pip runs only for
#      modules that do not import.
#
# Environment: EHCTL_VENV (default <repo>/.venv), EHCTL_PYTHON (python used to create
# the venv, default python3), EHCTL_SKIP_APT=1 to skip step 1.
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${EHCTL_VENV:-$repo_root/.venv}"

log() { printf '[deps] %s\n' "$*"; }

apt_packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libgtest-dev googletest libbenchmark-dev
  liblcm-dev liblcm-bin libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libsodium-dev
  python3 python3-venv python3-pip iproute2
  clang-14 libclang-rt-14-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
)

# pip requirement -> module it provides (checked by importing it).
python_packages=(
  "numpy:numpy"
  "matplotlib:matplotlib"
  "pytest:pytest"
  "pytest-xdist:xdist"       # scripts/run-tests.sh runs test/cli on two workers
  "pyyaml:yaml"
  "lcm:lcm"
  "python-can==4.6.1:can"
  "msgpack:msgpack"  # python-can's udp_multicast bus needs it
  # pinned: bridge/can/generated/ is compared with what this version generates
  "cantools==45.1.0:cantools"
  "pyarrow:pyarrow"          # ehctl campaign: the Parquet table
  "dask:dask"                # ehctl campaign --scheduler: a Dask distributed cluster
  "distributed:distributed"
)

# ---- 1. Debian packages ------------------------------------------------------
install_apt() {
  local missing=() pkg
  for pkg in "${apt_packages[@]}"; do
    if [ "$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)" != "install ok installed" ]; then
      missing+=("$pkg")
    fi
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    log "Debian packages: all ${#apt_packages[@]} installed"
    return
  fi
  log "Debian packages missing: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
      sudo=(sudo)
    else
      log "error: not root and no sudo; install as root: apt-get install -y ${missing[*]}"
      exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update
  "${sudo[@]}" apt-get install -y "${missing[@]}"
}

# ---- 2. Python virtualenv ----------------------------------------------------
venv_works() { [ -x "$venv/bin/python" ] && "$venv/bin/python" -m pip --version >/dev/null 2>&1; }

install_python() {
  if ! venv_works; then
    local python="${EHCTL_PYTHON:-python3}"
    log "creating virtualenv $venv with $("$python" -c 'import sys; print(sys.executable, sys.version.split()[0])')"
    rm -rf "$venv"
    "$python" -m venv "$venv"
  fi
  local missing=() entry
  for entry in "${python_packages[@]}"; do
    local req="${entry%%:*}"
    if ! "$venv/bin/python" -c "import ${entry#*:}" >/dev/null 2>&1; then
      missing+=("$req")
    elif [[ "$req" == *==* ]] && [ "$("$venv/bin/python" -c "import importlib.metadata as m; print(m.version('${req%%==*}'))" 2>/dev/null)" != "${req#*==}" ]; then
      missing+=("$req")  # installed, but not the pinned version
    fi
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    log "Python packages in $venv: all ${#python_packages[@]} importable"
    return
  fi
  log "Python packages missing: ${missing[*]}"
  "$venv/bin/python" -m pip install --disable-pip-version-check --quiet "${missing[@]}"
}

if [ "${EHCTL_SKIP_APT:-0}" != 1 ]; then
  install_apt
fi
install_python
