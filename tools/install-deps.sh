#!/usr/bin/env bash
# Installs every package softlab builds, tests and benchmarks with, from Debian 12.
# Non-interactive and idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  build-essential cmake ninja-build git pkg-config
  libeigen3-dev libtbb-dev libbenchmark-dev libbenchmark-tools
  liboctomap-dev libnanoflann-dev libgtest-dev libgmock-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  gnuplot-nox python3 python3-scipy libbullet-dev linux-perf
  clang-14 clang-format libfuzzer-14-dev libclang-rt-14-dev libosmesa6-dev libpng-dev
  valgrind libopenmpi-dev openmpi-bin slurm-wlm munge
  chromium python3-vtk9 nodejs
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The browser viewer's libraries (three.js, uPlot) and its test's driver (playwright-core), at
# the versions of the committed lock file; `softlab view` copies the libraries beside each page.
view="$(dirname "$0")/view"
if [ ! "$view/node_modules/.package-lock.json" -nt "$view/package-lock.json" ]; then
  # Debian 12's nodejs does not bring npm (its own package, npm); a Node.js from elsewhere
  # (NodeSource's) bundles it and conflicts with Debian's, so npm is installed only when missing.
  if ! command -v npm >/dev/null; then
    echo "install-deps: installing npm"
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends npm >/dev/null
  fi
  command -v npm >/dev/null || { echo "install-deps: npm is missing (Node.js's package manager)" >&2; exit 1; }
  echo "install-deps: npm ci in $view"
  npm ci --prefix "$view" --no-audit --no-fund --loglevel=error
fi
echo "install-deps: done"
