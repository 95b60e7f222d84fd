#!/usr/bin/env bash
# Measures scripts/demo.sh: seconds from the command to the console's window on screen
# (under Xvfb when there is no display), then stops the demo. Prints one line:
#   demo-timing: window after N s (build dir DIR)
# Usage: scripts/demo-timing.sh [demo.sh args...]   (CLICKGO_BUILD_DIR picks the build dir)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
for tool in xdotool; do
  command -v "$tool" >/dev/null 2>&1 || { echo "demo-timing: $tool is needed" >&2; exit 1; }
done
if [ -z "${DISPLAY:-}" ]; then
  exec xvfb-run -a -s "-screen 0 1400x900x24" "$0" "$@"
fi
log="$(mktemp /tmp/clickgo-demo-timing-XXXXXX.log)"
start=$(date +%s.%N)
setsid "$root/scripts/demo.sh" "$@" >"$log" 2>&1 &
demo=$!
found=0
for _ in $(seq 1 6000); do  # at most 10 minutes
  if xdotool search --onlyvisible --name "ClickGo console" >/dev/null 2>&1; then
    found=1
    break
  fi
  kill -0 "$demo" 2>/dev/null || break
  sleep 0.1
done
end=$(date +%s.%N)
kill -INT -- -"$demo" 2>/dev/null || true
wait "$demo" 2>/dev/null || true
if [ "$found" -ne 1 ]; then
  echo "demo-timing: no window (log: $log)" >&2
  tail -20 "$log" >&2
  exit 1
fi
printf 'demo-timing: window after %.1f s (build dir %s)\n' "$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')" \
  "${CLICKGO_BUILD_DIR:-$root/build}"
rm -f "$log"
