#!/usr/bin/env bash
# No file of the unpacked packages (programs and data alike) names the source tree or the
# build tree: installed programs find everything relative to themselves.
# Usage: check_paths.sh ROOT SOURCE_DIR BUILD_DIR
set -euo pipefail
root="$1"
src="${2%/}"
build="${3%/}"
programs=(clickgo-agent clickgo-agent-probe clickgo-console clickgo-project clickgo-calibrate)
for p in "${programs[@]}"; do
  if [ ! -x "$root/usr/bin/$p" ]; then
    echo "missing program $root/usr/bin/$p" >&2
    exit 1
  fi
done
count=$(find "$root" -type f | wc -l)
bad=$(grep -rlaF -e "$src" -e "$build" "$root" || true)
if [ -n "$bad" ]; then
  echo "these installed files name $src or $build:" >&2
  for f in $bad; do
    echo "  $f: $(grep -aoF -e "$src" -e "$build" "$f" | sort -u | head -3 | tr '\n' ' ')" >&2
  done
  exit 1
fi
echo "$count installed files, none names $src or $build"
