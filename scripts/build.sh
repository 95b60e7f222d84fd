#!/usr/bin/env bash
# Configures and builds ClickGo in build/ (Release, tests on). Usage: scripts/build.sh [cmake args...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CLICKGO_BUILD_DIR:-$root/build}"
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CLICKGO_BUILD_TYPE:-Release}" \
  -DBUILD_TESTING=ON "${launcher[@]}" "$@"
cmake --build "$build" -j "${CLICKGO_JOBS:-2}"
