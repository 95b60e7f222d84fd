#!/usr/bin/env bash
# The test command: installs what is missing, builds, runs every test (ctest).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$@"
build="${CLICKGO_BUILD_DIR:-$root/build}"
export SKIP_DEFAULT_XML=1
# Leftover Fast DDS shared-memory files of earlier killed runs are harmless but noisy.
cd "$build"
CLICKGO_BUILD_DIR="$build" "$root/scripts/sanitize.sh" --ci  # ASan+UBSan, fuzz: docs/HARDENING.md
ctest --output-on-failure -j "${CLICKGO_JOBS:-2}" --timeout 600
