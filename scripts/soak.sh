#!/usr/bin/env bash
# Soak run: a simulated robot (clickgo-agent) and the operator console, both real, under Xvfb,
# driven for hours by a scripted operator (xdotool) that turns with the arrow keys and sends
# click-to-go goals with the keyboard floor cursor (Shift+Up, Enter). Every minute it samples
# the memory and CPU of both programs, the video rate, the link and the robot's progress.
# At the end the agent gets SIGTERM and must exit 0, and none of the /dev/shm files the two
# programs had mapped may be left.
#
# Usage: scripts/soak.sh [--hours H] [--world FILE] [--out DIR] [--domain N]
#   --hours   how long (default 3; fractions allowed, e.g. 0.1)
#   --world   world file (default resources/worlds/test/soak_hall.yaml)
#   --out     where the logs go (default /tmp/clickgo-soak-<date>)
#   --domain  DDS domain id (default 231)
# Output: DIR/samples.tsv (one line a minute), DIR/agent.jsonl (the agent's events and ground
# truth), DIR/summary.txt (printed at the end). Exit 0 when the run met its checks.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
hours=3
world="$root/resources/worlds/test/soak_hall.yaml"
out="/tmp/clickgo-soak-$(date +%Y%m%d-%H%M%S)"
domain=231
while [ $# -gt 0 ]; do
  case "$1" in
    --hours) hours="$2"; shift 2 ;;
    --world) world="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "soak.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
bin="${CLICKGO_BUILD_DIR:-$root/build}/bin"
for exe in clickgo-agent clickgo-console; do
  [ -x "$bin/$exe" ] || { echo "soak.sh: $bin/$exe is missing (scripts/build.sh)" >&2; exit 1; }
done
for tool in Xvfb xdotool; do
  command -v "$tool" >/dev/null || { echo "soak.sh: $tool is missing (scripts/install-deps.sh)" >&2; exit 1; }
done
mkdir -p "$out"
seconds=$(awk -v h="$hours" 'BEGIN { printf "%d", h * 3600 }')

# Xvfb picks a free display itself and writes its number on fd 3.
Xvfb -displayfd 3 -screen 0 1400x900x24 -nolisten tcp 3>"$out/display" >"$out/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 1 100); do [ -s "$out/display" ] && break; sleep 0.1; done
kill -0 "$xvfb_pid" 2>/dev/null && [ -s "$out/display" ] ||
  { echo "soak.sh: Xvfb did not start (see $out/xvfb.log)" >&2; exit 1; }
export DISPLAY=":$(head -1 "$out/display")"
unset XAUTHORITY
agent_pid=""; console_pid=""
cleanup() {
  trap - INT TERM EXIT
  [ -n "$console_pid" ] && kill -TERM "$console_pid" 2>/dev/null || true
  [ -n "$agent_pid" ] && kill -TERM "$agent_pid" 2>/dev/null || true
  sleep 1
  kill -TERM "$xvfb_pid" 2>/dev/null || true
  wait 2>/dev/null || true
}
trap 'cleanup; exit 130' INT TERM
trap cleanup EXIT

robot_id="soak-$$"
"$bin/clickgo-agent" --robot "$root/resources/robots/webot.yaml" --world "$world" \
  --domain "$domain" --robot-id "$robot_id" --log-json >"$out/agent.jsonl" 2>"$out/agent.log" &
agent_pid=$!
"$bin/clickgo-console" --domain "$domain" --robot-id "$robot_id" \
  --latency-log "$out/latency.log" >"$out/console.log" 2>&1 &
console_pid=$!
# Our console's window, by its pid: never another program's on another display.
wid=$(timeout 30 xdotool search --sync --onlyvisible --all --pid "$console_pid" --name '^ClickGo' |
  head -1 || true)
[ -n "$wid" ] || { echo "soak.sh: the console window did not appear (see $out/console.log)" >&2; exit 1; }
xdotool windowmove "$wid" 0 0 windowsize "$wid" 1400 900
sleep 5

# Resident memory (KiB) and CPU seconds used so far, from /proc.
rss_kib() { awk '/^VmRSS/ { print $2 }' "/proc/$1/status" 2>/dev/null || echo 0; }
cpu_s() {
  awk -v hz="$(getconf CLK_TCK)" '{ sub(/.*\) /, ""); print ($12 + $13) / hz }' \
    "/proc/$1/stat" 2>/dev/null || echo 0
}
count() { grep -c "$1" "$out/agent.jsonl" || true; }
frames() { wc -l <"$out/latency.log" 2>/dev/null || echo 0; }

printf 'time\telapsed_min\tagent_rss_mib\tagent_cpu_pct\tconsole_rss_mib\tconsole_cpu_pct\tvideo_fps\tlink\tgoals_arrived\tgoals_other\tdistance_m\tgoals_refused\n' \
  >"$out/samples.tsv"
start_s=$(date +%s)
last_sample_s=$start_s
last_agent_cpu=$(cpu_s "$agent_pid"); last_console_cpu=$(cpu_s "$console_pid")
last_frames=$(frames)
sample() {
  local now; now=$(date +%s)
  local dt=$((now - last_sample_s)); [ "$dt" -gt 0 ] || return 0
  local a_cpu c_cpu f
  a_cpu=$(cpu_s "$agent_pid"); c_cpu=$(cpu_s "$console_pid"); f=$(frames)
  local link; link=$( (grep '"event":"link"' "$out/agent.jsonl" || true) | tail -1 |
    sed 's/.*"state":"\([a-z]*\)".*/\1/')
  local dist
  dist=$( (grep '"event":"sim_truth"' "$out/agent.jsonl" || true) | awk -F'[:,}]' '
    { x = $6; y = $8; if (n++) d += sqrt((x - px) ^ 2 + (y - py) ^ 2); px = x; py = y }
    END { printf "%.1f", d }')
  printf '%s\t%.1f\t%.1f\t%.1f\t%.1f\t%.1f\t%.1f\t%s\t%s\t%s\t%s\t%s\n' "$(date +%T)" \
    "$(awk -v s=$((now - start_s)) 'BEGIN { print s / 60 }')" \
    "$(awk -v k="$(rss_kib "$agent_pid")" 'BEGIN { print k / 1024 }')" \
    "$(awk -v a="$a_cpu" -v b="$last_agent_cpu" -v t="$dt" 'BEGIN { print 100 * (a - b) / t }')" \
    "$(awk -v k="$(rss_kib "$console_pid")" 'BEGIN { print k / 1024 }')" \
    "$(awk -v a="$c_cpu" -v b="$last_console_cpu" -v t="$dt" 'BEGIN { print 100 * (a - b) / t }')" \
    "$(awk -v a="$f" -v b="$last_frames" -v t="$dt" 'BEGIN { print (a - b) / t }')" \
    "${link:-none}" "$(count '"state":"arrived"')" \
    "$( (grep '"event":"nav_state"' "$out/agent.jsonl" || true) | grep -c '"state":"\(failed\|cancelled\)"' || true)" \
    "$dist" "$(count goal_refused)" >>"$out/samples.tsv"
  last_sample_s=$now; last_agent_cpu=$a_cpu; last_console_cpu=$c_cpu; last_frames=$f
}

# The scripted operator: turn a random amount (arrow key held), then put the floor cursor
# 1.5-2.5 m ahead and press Enter; wait for the goal to end (or 30 s), now and then cancel one
# early (Esc) or take over with the arrows while it drives.
cycle=0
not_sent=0
stuck=0
recoveries=0
while [ $(($(date +%s) - start_s)) -lt "$seconds" ]; do
  kill -0 "$agent_pid" 2>/dev/null || { echo "soak.sh: the agent died" >&2; break; }
  kill -0 "$console_pid" 2>/dev/null || { echo "soak.sh: the console died" >&2; break; }
  xdotool windowactivate --sync "$wid" 2>/dev/null || true
  xdotool mousemove 1395 895
  if [ "$stuck" -ge 2 ]; then
    # Two cursors in a row refused (a wall or a person right ahead): do what an operator
    # does, back up a little and turn around.
    xdotool keydown Down; sleep 1.2; xdotool keyup Down; sleep 0.3
    xdotool keydown Left; sleep 3; xdotool keyup Left; sleep 0.3
    stuck=0; recoveries=$((recoveries + 1))
  fi
  key=Left; [ $((RANDOM % 2)) -eq 0 ] && key=Right
  xdotool keydown "$key"; sleep "0.$((2 + RANDOM % 8))"; [ $((RANDOM % 2)) -eq 0 ] && sleep 1
  xdotool keyup "$key"
  sleep 0.5
  xdotool key shift+Up
  for _ in $(seq 1 $((RANDOM % 10))); do xdotool key shift+Up; done
  before=$(grep -c '"event":"\(nav_state\|goal_refused\)"' "$out/agent.jsonl" || true)
  xdotool key Return
  case $((cycle % 10)) in
    7) sleep 2; xdotool key Escape ;;                                    # cancel early
    9) sleep 2; xdotool keydown Down; sleep 0.6; xdotool keyup Down ;;   # take over
    *) for i in $(seq 1 60); do
         sleep 0.5
         news=$( (grep '"event":"\(nav_state\|goal_refused\)"' "$out/agent.jsonl" || true) |
           tail -n +$((before + 1)))
         grep -q '"state":"\(arrived\|failed\|cancelled\|idle\)"\|goal_refused' <<<"$news" && break
         # The console refused the cursor (a wall, too far): nothing reached the agent.
         [ "$i" -ge 6 ] && [ -z "$news" ] && { not_sent=$((not_sent + 1)); stuck=$((stuck + 1)); break; }
         [ -n "$news" ] && stuck=0
       done ;;
  esac
  cycle=$((cycle + 1))
  [ $(($(date +%s) - last_sample_s)) -ge 60 ] && sample
done
sample
end_s=$(date +%s)

# Stop: SIGTERM to the agent first (the console stays, as an operator would), then the console.
# Their shared-memory files (segments, port files of this private domain) must all go.
shm_files=$( (cat "/proc/$agent_pid/maps" "/proc/$console_pid/maps" 2>/dev/null || true) |
  (grep -o '/dev/shm/[^ ]*' || true) | sort -u)
kill -TERM "$agent_pid" 2>/dev/null || true
agent_rc=0; wait "$agent_pid" || agent_rc=$?
agent_pid=""
kill -TERM "$console_pid" 2>/dev/null || true
console_rc=0; wait "$console_pid" || console_rc=$?
console_pid=""
sleep 1
shm_left=0
for f in $shm_files; do [ -e "$f" ] && { echo "soak.sh: $f left behind" >&2; shm_left=$((shm_left + 1)); }; done

{
  echo "soak: $(awk -v s=$((end_s - start_s)) 'BEGIN { printf "%.2f", s / 3600 }') h on $(basename "$world" .yaml), $cycle operator cycles ($not_sent floor cursors refused by the console, $recoveries back-up-and-turn recoveries)"
  awk -F'\t' 'NR == 2 { a0 = $3; c0 = $5 } NR > 1 {
      n++; a = $3; c = $5; if ($3 > amax) amax = $3; if ($5 > cmax) cmax = $5
      acpu += $4; ccpu += $6; fps += $7; if ($7 < fmin || n == 1) fmin = $7
      if ($8 != "up") lost++; arr = $9; oth = $10; dist = $11; ref = $12 }
    END {
      if (n == 0) { print "no sample was taken (the run was shorter than a minute)"; exit }
      printf "agent RSS %.1f -> %.1f MiB (max %.1f), CPU %.1f %% mean\n", a0, a, amax, acpu / n
      printf "console RSS %.1f -> %.1f MiB (max %.1f), CPU %.1f %% mean\n", c0, c, cmax, ccpu / n
      printf "video %.1f fps mean, %.1f fps lowest minute\n", fps / n, fmin
      printf "link not up in %d of %d samples\n", lost, n
      printf "goals arrived %d, failed or cancelled %d, refused %d, distance driven %s m\n", arr, oth, ref, dist }' \
    "$out/samples.tsv"
  echo "agent exit code on SIGTERM: $agent_rc, console: $console_rc"
  echo "/dev/shm files of the two programs left after they exited: $shm_left of $(echo "$shm_files" | grep -c . || true)"
} | tee "$out/summary.txt"
[ "$agent_rc" -eq 0 ] && [ "$console_rc" -eq 0 ] && [ "$shm_left" -eq 0 ]
