#!/usr/bin/env bash
# Console figures (not a test): glass-to-glass video latency (capture stamp -> frame painted
# in the console, robot clock via the heartbeat's clock offset) p50 / p99, frame rate, console
# CPU (% of one core) and memory, with a real agent on the simulator streaming 30 fps.
#
# Usage: tests/e2e/console_figures.sh [BUILD_DIR] [SECONDS] [WORLD]
#   (re-runs itself under xvfb-run when there is no display)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "${1:-${CLICKGO_BUILD_DIR:-$root/build}}" && pwd)"
seconds="${2:-30}"
world="${3:-open_space}"
if [ -z "${DISPLAY:-}" ]; then
  exec xvfb-run -a -s "-screen 0 1400x900x24" "$0" "$build" "$seconds" "$world"
fi
bin="$build/bin"
out="$(mktemp -d /tmp/clickgo-figures-XXXXXX)"
domain=$((150 + RANDOM % 80))
id="figures-$$"
"$bin/clickgo-agent" --robot "$root/resources/robots/webot.yaml" \
  --world "$root/resources/worlds/$world.yaml" --domain "$domain" --robot-id "$id" --log-json \
  >"$out/agent.jsonl" 2>"$out/agent.stderr" &
agent=$!
XDG_CONFIG_HOME="$out" "$bin/clickgo-console" --domain "$domain" --robot-id "$id" \
  --latency-log "$out/latency.txt" --quit-after $((seconds + 8)) \
  >"$out/console.stdout" 2>"$out/console.stderr" &
console=$!
trap 'kill -INT $agent 2>/dev/null; kill $console 2>/dev/null; wait 2>/dev/null; rm -rf "$out"' EXIT

sleep 5  # discovery, description, clock sync
wid="$(timeout 10 xdotool search --onlyvisible --name '^ClickGo' | head -1 || true)"
if [ -n "$wid" ]; then
  xdotool windowmove "$wid" 0 0 windowsize "$wid" 1400 900
  xdotool mousemove 500 600  # over the floor: the hover check and footprint run every frame
fi
ticks() { awk '{print $14 + $15}' "/proc/$console/stat"; }
hz="$(getconf CLK_TCK)"
lines0="$(wc -l <"$out/latency.txt")"
c0="$(ticks)"
t0="$(date +%s.%N)"
sleep "$seconds"
c1="$(ticks)"
t1="$(date +%s.%N)"
rss_kb="$(awk '/VmRSS/ {print $2}' "/proc/$console/status")"
hwm_kb="$(awk '/VmHWM/ {print $2}' "/proc/$console/status")"
tail -n +"$((lines0 + 1))" "$out/latency.txt" | head -n "$(( $(wc -l <"$out/latency.txt") - lines0 ))" \
  | awk '{print $2 * 1000.0}' | sort -n >"$out/lat_sorted.txt"
n="$(wc -l <"$out/lat_sorted.txt")"
if [ "$n" -eq 0 ]; then
  echo "no painted frames measured (see $out)"; trap - EXIT; exit 1
fi
pct() { awk -v p="$1" -v n="$n" 'NR == int((n - 1) * p / 100) + 1 {printf "%.1f", $1}' "$out/lat_sorted.txt"; }
cpu="$(awk -v a="$c0" -v b="$c1" -v hz="$hz" -v t0="$t0" -v t1="$t1" \
  'BEGIN {printf "%.1f", 100.0 * (b - a) / hz / (t1 - t0)}')"
fps="$(awk -v n="$n" -v t0="$t0" -v t1="$t1" 'BEGIN {printf "%.1f", n / (t1 - t0)}')"
echo "console figures over ${seconds} s ($world, $(nproc) cores, $(uname -m)):"
echo "  frames painted           $n ($fps fps)"
echo "  glass-to-glass latency   p50 $(pct 50) ms   p99 $(pct 99) ms   max $(tail -1 "$out/lat_sorted.txt" | awk '{printf "%.1f", $1}') ms"
echo "  console CPU              $cpu % of one core"
echo "  console memory           RSS $((rss_kb / 1024)) MiB (peak $((hwm_kb / 1024)) MiB)"
