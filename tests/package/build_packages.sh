#!/usr/bin/env bash
# Fixture of the package tests: cpack in the build tree, then every .deb unpacked with
# dpkg-deb -x into one root (as dpkg would lay them out on a robot).
# Usage: build_packages.sh BUILD_DIR OUT_DIR
set -euo pipefail
build="$1"
out="$2"
rm -rf "$out"
mkdir -p "$out/root"
start=$(date +%s)
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$out" >"$out/cpack.log" 2>&1 || {
  cat "$out/cpack.log" >&2
  exit 1
}
shopt -s nullglob
debs=("$out"/*.deb)
for name in clickgo-agent clickgo-console clickgo-tools; do
  found=("$out/${name}_"*.deb)
  if [ ${#found[@]} -ne 1 ]; then
    echo "no (or several) $name package in $out: ${debs[*]}" >&2
    exit 1
  fi
done
for deb in "${debs[@]}"; do
  dpkg-deb -x "$deb" "$out/root"
  printf '%s  %s kB\n' "$(basename "$deb")" "$(( $(stat -c %s "$deb") / 1024 ))"
  dpkg-deb -f "$deb" Package Depends Recommends | sed 's/^/  /'
done
echo "cpack and unpack: $(( $(date +%s) - start )) s"
