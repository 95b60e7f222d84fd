#!/usr/bin/env bash
# The README's first command: installs what is missing, builds the agent and the console
# (nothing else: no test), then starts a simulated robot
# (clickgo-agent on a world of resources/worlds/) and the operator console on a free DDS domain.
# Ctrl-C, or closing the console window, stops both.
#
# Usage: scripts/demo.sh [--world NAME|FILE] [--domain N] [--robot FILE] [--noise ideal|realistic]
#                        [--no-build]
#   --world   world name in resources/worlds/ (default open_space) or a world file
#   --domain  DDS domain id (default: a random free one in 100..230)
#   --robot   robot file (default resources/robots/webot.yaml)
#   --noise   the simulated robot's errors: ideal (default) or realistic (calibration, joints,
#             odometry, lidar: a real robot's; see docs/AGENT.md)
#   --no-build  skip install and build (use what is in the build directory)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
world="open_space"
domain=""
robot="$root/resources/robots/webot.yaml"
do_build=1
noise="ideal"
while [ $# -gt 0 ]; do
  case "$1" in
    --world) world="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --robot) robot="$2"; shift 2 ;;
    --noise) noise="$2"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "demo.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done

case "$noise" in
  ideal|realistic) ;;
  *) echo "demo.sh: --noise must be ideal or realistic, not '$noise'" >&2; exit 2 ;;
esac
if [ -f "$world" ]; then
  world_file="$world"
else
  world_file="$root/resources/worlds/$world.yaml"
fi
if [ ! -f "$world_file" ]; then
  echo "demo.sh: no world '$world'. Worlds:" >&2
  ls "$root/resources/worlds" | sed -n 's/\.yaml$//p' | sed 's/^/  /' >&2
  exit 2
fi

build="${CLICKGO_BUILD_DIR:-$root/build}"
if [ "$do_build" -eq 1 ]; then
  "$root/scripts/install-deps.sh"
  # Only what the demo runs: the agent, the console and the libraries they link. The tree is
  # the one scripts/build.sh and scripts/test.sh use (configured the same way, once), so
  # their builds reuse this one and the other way round.
  if [ ! -f "$build/CMakeCache.txt" ]; then
    launcher=()
    if command -v ccache >/dev/null 2>&1; then
      launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
    fi
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${CLICKGO_BUILD_TYPE:-Release}" \
      -DBUILD_TESTING=ON "${launcher[@]}"
  fi
  cmake --build "$build" -j "${CLICKGO_JOBS:-2}" --target clickgo-agent clickgo-console
fi
bin="$build/bin"
for exe in clickgo-agent clickgo-console; do
  if [ ! -x "$bin/$exe" ]; then
    echo "demo.sh: $bin/$exe is missing (did the build fail?)" >&2
    exit 1
  fi
done
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
  echo "demo.sh: no display. Run it in a desktop session (or: xvfb-run -a scripts/demo.sh)." >&2
  exit 1
fi

# A free domain: nobody bound to its discovery port (Fast DDS: 7400 + 250 * domain).
port_in_use() {
  if command -v ss >/dev/null 2>&1; then
    ss -Huln "sport = :$1" 2>/dev/null | grep -q .
  else
    grep -qi ":$(printf '%04X' "$1") " /proc/net/udp /proc/net/udp6 2>/dev/null
  fi
}
if [ -z "$domain" ]; then
  for _ in $(seq 1 50); do
    domain=$((100 + RANDOM % 131))
    port_in_use $((7400 + 250 * domain)) || break
  done
fi
robot_id="demo-$$"
echo "[demo] world $(basename "$world_file" .yaml), robot $(basename "$robot" .yaml), DDS domain $domain"

agent_pid=""
console_pid=""
cleanup() {
  trap - INT TERM EXIT
  if [ -n "$console_pid" ] && kill -0 "$console_pid" 2>/dev/null; then
    kill -TERM "$console_pid" 2>/dev/null || true
  fi
  if [ -n "$agent_pid" ] && kill -0 "$agent_pid" 2>/dev/null; then
    kill -INT "$agent_pid" 2>/dev/null || true  # the agent stops the robot and leaves cleanly
    for _ in $(seq 1 50); do
      kill -0 "$agent_pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -KILL "$agent_pid" 2>/dev/null || true
  fi
  wait 2>/dev/null || true
  echo "[demo] stopped"
}
trap 'cleanup; exit 130' INT TERM
trap cleanup EXIT

logs="$(mktemp -d /tmp/clickgo-demo-XXXXXX)"
"$bin/clickgo-agent" --robot "$robot" --world "$world_file" --domain "$domain" \
  --robot-id "$robot_id" --sim-noise "$noise" --log-json >"$logs/agent.jsonl" 2>"$logs/agent.log" &
agent_pid=$!
"$bin/clickgo-console" --domain "$domain" --robot-id "$robot_id" &
console_pid=$!
echo "[demo] agent pid $agent_pid (events in $logs/agent.jsonl), console pid $console_pid"
echo "[demo] close the window or press Ctrl-C to stop"
set +e
wait -n "$agent_pid" "$console_pid"
set -e
if ! kill -0 "$agent_pid" 2>/dev/null; then
  echo "[demo] the agent stopped (see $logs/agent.log); closing the console" >&2
else
  echo "[demo] the console was closed; stopping the agent"
fi
