#!/usr/bin/env bash
# Sanitizer runs of the core, safety, transport and agent tests (CI calls it from test.sh).
# Usage: scripts/sanitize.sh [--ci] [address] [thread] [undefined] [fuzz]
#   (default: $CLICKGO_SANITIZE_KINDS, else address thread fuzz)
#   --ci: what CI runs (scripts/test.sh), the subset verified green and within CI's time
#   budget: address on tests/core and tests/safety, and fuzz (docs/HARDENING.md says why).
#   address = AddressSanitizer + UBSan + LeakSanitizer; thread = ThreadSanitizer;
#   fuzz = the libFuzzer targets of tests/fuzz (clang, ASan + UBSan), each run for
#   $CLICKGO_FUZZ_SECONDS (default 20) from its committed corpus tests/fuzz/corpus/<target>.
# Each kind builds its own tree, $CLICKGO_SAN_BUILD_BASE-<kind> (default build-san-<kind> next
# to the main build), with only those test targets, and runs their ctest tests with the
# suppressions of tests/sanitizers/ (each entry says why). Any report fails the run.
# CLICKGO_SAN_DIRS="tests/core ..." picks the folders (default: all four), and
# CLICKGO_SAN_DIRS_<kind> (e.g. CLICKGO_SAN_DIRS_thread) those of one kind;
# CLICKGO_SAN_TESTS=<ctest -R regex> narrows the tests.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
main_build="${CLICKGO_BUILD_DIR:-$root/build}"
base="${CLICKGO_SAN_BUILD_BASE:-${main_build%/}-san}"
jobs="${CLICKGO_JOBS:-2}"
if [ "${1:-}" = --ci ]; then
  shift
  : "${CLICKGO_SANITIZE_KINDS:=address fuzz}"
  : "${CLICKGO_SAN_DIRS_address:=tests/core tests/safety}"
fi
kinds=("$@")
# shellcheck disable=SC2206  # a list of words
[ ${#kinds[@]} -gt 0 ] || kinds=(${CLICKGO_SANITIZE_KINDS:-address thread fuzz})
supp="$root/tests/sanitizers"
# Test folder: the targets it needs. Built and run one folder after the other, so the cheap
# folders report first.
all_dirs="tests/core tests/safety tests/transport tests/agent"
declare -A targets=(
  [tests/core]="test_core test_project_cli"
  [tests/safety]="test_safety"
  [tests/transport]="test_transport transport_peer"
  [tests/agent]="test_agent_unit test_agent_dds clickgo-agent clickgo-test-console")
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
# Runtime options: every report is an error. Set before the build too: gtest_discover_tests
# runs the test programs while building.
# new_delete_type_mismatch=0: Fast DDS 2.9's RTPSWriter::~RTPSWriter (inside libfastrtps, on
# every DataWriter deleted) frees an 88-byte object with a 56-byte sized delete; ASan cannot
# scope this check to one library, so it is off (core and safety were clean with it on).
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=0:check_initialization_order=1:strict_init_order=0:new_delete_type_mismatch=0"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="suppressions=$supp/ubsan.supp:print_stacktrace=1:halt_on_error=1:print_summary=1"
export TSAN_OPTIONS="suppressions=$supp/tsan.supp:print_suppressions=0:second_deadlock_stack=1:history_size=4"
export SKIP_DEFAULT_XML=1
status=0
fuzz() {
  local build="$base-fuzz" start built t seconds="${CLICKGO_FUZZ_SECONDS:-20}"
  start=$(date +%s)
  echo "== sanitize: fuzz in $build"
  mkdir -p "$build"
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DBUILD_TESTING=ON -DCLICKGO_FUZZ=ON -DCLICKGO_SANITIZE=address -DCLICKGO_BUILD_CONSOLE=OFF \
    -DCLICKGO_BUILD_BENCHMARKS=OFF "${launcher[@]}" >"$build/configure.log" 2>&1 ||
    { cat "$build/configure.log"; return 1; }
  cmake --build "$build" -j "$jobs" --target clickgo_fuzz
  built=$(date +%s)
  mkdir -p "$build/artifacts"
  for t in "$root"/tests/fuzz/corpus/*/; do
    t=$(basename "$t")
    local found="$build/found/$t"
    rm -rf "$found" && mkdir -p "$found"
    # New inputs go to $found; the committed corpus is only read.
    if ! "$build/bin/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "$found" \
      "$root/tests/fuzz/corpus/$t" >"$build/$t.log" 2>&1; then
      tail -60 "$build/$t.log"
      echo "== sanitize: fuzz: $t FAILED (input in $build/artifacts)"
      return 1
    fi
    echo "== sanitize: fuzz: $t: $(grep -o 'stat::number_of_executed_units: [0-9]*' "$build/$t.log" | awk '{print $2}') runs, no crash"
  done
  echo "== sanitize: fuzz: build $((built - start)) s, runs $(($(date +%s) - built)) s"
}
for kind in "${kinds[@]}"; do
  if [ "$kind" = fuzz ]; then
    fuzz || status=1
    continue
  fi
  build="$base-$kind"
  start=$(date +%s)
  mkdir -p "$build"
  echo "== sanitize: $kind in $build"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON \
    -DCLICKGO_SANITIZE="$kind" -DCLICKGO_BUILD_CONSOLE=OFF -DCLICKGO_BUILD_BENCHMARKS=OFF \
    "${launcher[@]}" >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
  build_s=0
  test_s=0
  kind_dirs="CLICKGO_SAN_DIRS_$kind"
  for d in ${!kind_dirs:-${CLICKGO_SAN_DIRS:-$all_dirs}}; do
    t0=$(date +%s)
    # shellcheck disable=SC2086  # the target list splits on spaces
    cmake --build "$build" -j "$jobs" --target ${targets[$d]}
    t1=$(date +%s)
    (cd "$build/$d" && ctest --output-on-failure -j "$jobs" --timeout 900 \
      ${CLICKGO_SAN_TESTS:+-R "$CLICKGO_SAN_TESTS"}) || status=1
    t2=$(date +%s)
    echo "== sanitize: $kind: $d: build $((t1 - t0)) s, tests $((t2 - t1)) s"
    build_s=$((build_s + t1 - t0))
    test_s=$((test_s + t2 - t1))
  done
  echo "== sanitize: $kind: build $build_s s, tests $test_s s, total $(($(date +%s) - start)) s"
done
exit $status
