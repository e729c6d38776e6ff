#!/usr/bin/env bash
# Configures and builds the Release tree (build/release) with all cores.
# A new tree uses Ninja when it is installed (scripts/setup.sh installs it): it
# compiles a target's objects while the libraries it links are still being
# built, so both cores stay busy at the end of each library (issue 18, build
# time). An existing tree keeps the generator it was configured with.
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
if [ ! -f build/release/CMakeCache.txt ] && command -v ninja >/dev/null 2>&1; then
  generator=(-G Ninja)
fi
cmake --preset release "${generator[@]}" >/dev/null
cmake --build --preset release -j "$(nproc)"
