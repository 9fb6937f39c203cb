#!/usr/bin/env bash
# Installs the Debian packages roughride needs, only those missing.
# Runs `apt-get update` once before the first install (a fresh machine's
# package lists are empty). Uses sudo when not root.
#   --fuzz  also clang (for `make fuzz` only; `make test` never needs it)
set -euo pipefail
packages=(
  cmake make g++ pkg-config
  libeigen3-dev libyaml-cpp-dev libmuparser-dev libcli11-dev libfmt-dev
  libkissfft-dev nlohmann-json3-dev libsundials-dev libnlopt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-scipy time
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-matplotlib
)
if [ "${1:-}" = "--fuzz" ]; then packages=(clang); fi
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing missing packages: ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
