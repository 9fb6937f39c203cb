#!/usr/bin/env bash
# Installs the Debian packages roughride needs, only those missing.
# Runs `apt-get update` once before the first install (a fresh machine's
# package lists are empty). Uses sudo when not root.
#   --fuzz  also clang (for `make fuzz` only; `make test` never needs it)
#   --test  also Chromium, for the test that opens the HTML report in a
#           headless browser; where it cannot be installed that test is
#           skipped with a message, the rest of `make test` runs
set -euo pipefail
packages=(
  cmake make g++ pkg-config
  libeigen3-dev libyaml-cpp-dev libmuparser-dev libcli11-dev libfmt-dev
  libkissfft-dev nlohmann-json3-dev libsundials-dev libnlopt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-scipy time
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-matplotlib python3-yaml python3-dask python3-distributed python3-pandas
)
optional=()
if [ "${1:-}" = "--fuzz" ]; then packages=(clang); fi
if [ "${1:-}" = "--test" ]; then optional=(chromium fonts-dejavu-core); fi
is_installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=()
for p in "${packages[@]}"; do is_installed "$p" || missing+=("$p"); done
missing_optional=()
for p in "${optional[@]}"; do is_installed "$p" || missing_optional+=("$p"); done
[ ${#missing[@]} -eq 0 ] && [ ${#missing_optional[@]} -eq 0 ] && exit 0
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing missing packages: ${missing[*]}" >&2
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
  updated=1
fi
if [ ${#missing_optional[@]} -gt 0 ]; then
  echo "installing packages for the browser test: ${missing_optional[*]}" >&2
  if ! { [ -n "${updated:-}" ] || $SUDO apt-get update -q; } ||
     ! $SUDO apt-get install -y -q --no-install-recommends "${missing_optional[@]}"; then
    echo "warning: could not install ${missing_optional[*]}: the headless-browser test of the HTML report will be skipped" >&2
  fi
fi
