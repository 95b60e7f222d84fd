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
best_cpu=""
TIMEFORMAT='%R %U %S'
for run in 1 2 3; do
  # bash's `time` keyword: wall, user and system seconds of the whole process.
  t=$( { time "$bin" --robot "$robot" --batch < "$work/pixels.txt" > "$work/floor.txt"; } 2>&1 )
  read -r secs user sys <<< "$t"
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.3f", u + s }')
  echo "run $run: $n pixels in $secs s wall, $cpu s CPU"
  if [[ -z "$best" ]] || awk -v a="$secs" -v b="$best" 'BEGIN { exit !(a < b) }'; then best="$secs"; fi
  if [[ -z "$best_cpu" ]] || awk -v a="$cpu" -v b="$best_cpu" 'BEGIN { exit !(a < b) }'; then best_cpu="$cpu"; fi
done
lines=$(wc -l < "$work/floor.txt")
refused=$(grep -c '^nan nan$' "$work/floor.txt" || true)
[[ "$lines" -eq "$n" ]] || { echo "expected $n output lines, got $lines" >&2; exit 1; }
awk -v n="$n" -v s="$best" -v c="$best_cpu" -v r="$refused" \
  'BEGIN { printf "clickgo-project --batch: %d pixels (%d refused), best of 3: %.3f s wall = %.0f pixels/s (CPU %.3f s = %.0f pixels/s)\n", n, r, s, n / s, c, n / (c > 0 ? c : 1e-9) }'
