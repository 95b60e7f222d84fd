#!/usr/bin/env bash
# Builds the Debian packages clickgo-agent, clickgo-console and clickgo-tools into
# build/packages/ (CPack DEB; docs/INSTALL.md). Installs what is missing, builds only the
# packaged programs in the build tree (build/, shared with scripts/build.sh), runs cpack and,
# when installed, lintian.
#
# Usage: scripts/package.sh [--no-deps] [--no-lintian] [cmake args...]
#   then on the robot:   sudo apt install ./build/packages/clickgo-agent_*.deb
#   and on the console:  sudo apt install ./build/packages/clickgo-console_*.deb
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CLICKGO_BUILD_DIR:-$root/build}"
out="$root/build/packages"
deps=1
lint=1
while [ $# -gt 0 ]; do
  case "$1" in
    --no-deps) deps=0; shift ;;
    --no-lintian) lint=0; shift ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) break ;;
  esac
done
if [ "$deps" -eq 1 ]; then
  "$root/scripts/install-deps.sh"
fi
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr \
  -DCPACK_PACKAGE_DIRECTORY="$out" "${launcher[@]}" "$@"
cmake --build "$build" -j "${CLICKGO_JOBS:-2}" --target clickgo-agent clickgo-agent-probe \
  clickgo-console clickgo-project clickgo-calibrate clickgo-bench
rm -f "$out"/clickgo-*.deb
(cd "$build" && cpack -G DEB --config CPackConfig.cmake -B "$out")
echo "[package] built:"
for deb in "$out"/clickgo-*.deb; do
  printf '  %s  %s kB\n' "${deb#"$root"/}" "$(( $(stat -c %s "$deb") / 1024 ))"
done
if [ "$lint" -eq 1 ]; then
  if command -v lintian >/dev/null 2>&1; then
    "$root/tests/package/lintian.sh" "$out" "$root/tests/package/lintian-allowed.txt"
  else
    echo "[package] lintian is not installed: not checked"
  fi
fi
echo "[package] on the robot: sudo apt install ./${out#"$root"/}/clickgo-agent_*.deb"
