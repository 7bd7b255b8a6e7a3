#!/usr/bin/env bash
# Builds oneTBB from Debian's own source package with -fsanitize=thread into
# build/tbb-tsan/ (about a minute), for the tsan preset. Debian's libtbb is not instrumented,
# so ThreadSanitizer cannot see how it hands tasks between threads and reports every handoff
# as a race; an instrumented libtbb makes the reports mean something. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD/build/tbb-tsan
[ -f "$root/lib/cmake/TBB/TBBConfig.cmake" ] && { echo "build-tbb-tsan: $root is ready"; exit 0; }
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
if ! apt-get source --print-uris onetbb >/dev/null 2>&1; then
  # Enable Debian's source lists (the same mirrors as the binary lists).
  for f in /etc/apt/sources.list.d/debian.sources; do
    [ -f "$f" ] && sed 's/^Types: deb$/Types: deb-src/' "$f" | $SUDO tee /etc/apt/sources.list.d/debian-src.sources >/dev/null
  done
  $SUDO apt-get update -qq
fi
mkdir -p build/tbb-src
(cd build/tbb-src && apt-get source -qq onetbb >/dev/null)
src=$(ls -d build/tbb-src/onetbb-*/ | head -n 1)
# No hwloc search: OpenMPI's set-up brings libhwloc-dev, with which TBB would also configure its
# tbbbind library, which the build below does not make and the install would then miss.
cmake -S "$src" -B build/tbb-src/build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_TEST=OFF \
  -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF -DTBB_SANITIZE=thread \
  -DTBB_DISABLE_HWLOC_AUTOMATIC_SEARCH=ON -DCMAKE_INSTALL_PREFIX="$root" >/dev/null
cmake --build build/tbb-src/build --target tbb >/dev/null
cmake --install build/tbb-src/build >/dev/null
echo "build-tbb-tsan: installed $root"
