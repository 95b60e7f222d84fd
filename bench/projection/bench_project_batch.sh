#!/usr/bin/env bash
# Times `clickgo-project --batch` on N pixels (default 1,000,000) of the strongly distorted
# 1280x720 rover camera (resources/robots/rover.yaml, k1 = -0.35), the whole process with
# its I/O, and prints pixels per second.
#   bench/projection/bench_project_batch.sh [BUILD_DIR] [N]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-${CLICKGO_BUILD_DIR:-$root/build}}"
n="${2:-1000000}"
bin="$build/bin/clickgo-project"
robot="$root/resources/robots/rover.yaml"
[[ -x "$bin" ]] || { echo "no $bin: build the clickgo-project target first" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Random sub-pixel positions over the whole image, fixed seed.
awk -v n="$n" 'BEGIN { srand(12345); for (i = 0; i < n; i++) printf "%.3f %.3f\n", rand() * 1280, rand() * 720 }' \
  > "$work/pixels.txt"
best=""
for run in 1 2 3; do
  start=$(date +%s.%N)
  "$bin" --robot "$robot" --batch < "$work/pixels.txt" > "$work/floor.txt"
  end=$(date +%s.%N)
  secs=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.6f", b - a }')
  echo "run $run: $n pixels in $secs s"
  if [[ -z "$best" ]] || awk -v a="$secs" -v b="$best" 'BEGIN { exit !(a < b) }'; then best="$secs"; fi
done
lines=$(wc -l < "$work/floor.txt")
refused=$(grep -c '^nan nan$' "$work/floor.txt" || true)
[[ "$lines" -eq "$n" ]] || { echo "expected $n output lines, got $lines" >&2; exit 1; }
awk -v n="$n" -v s="$best" -v r="$refused" \
  'BEGIN { printf "clickgo-project --batch: %d pixels (%d refused) in %.3f s (best of 3): %.0f pixels/s\n", n, r, s, n / s }'
