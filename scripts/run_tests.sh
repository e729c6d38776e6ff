#!/usr/bin/env bash
# README command 2: set up, build, and run the whole CTest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
ctest --test-dir build/release --output-on-failure -j "$(nproc)" --timeout 900
