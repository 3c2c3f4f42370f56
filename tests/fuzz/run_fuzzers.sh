#!/usr/bin/env bash
# A fuzzing session: builds the libFuzzer harnesses with clang + ASan + UBSan and runs each one
# for a while, two at a time, from a working copy of the checked-in corpus.
#
#   tests/fuzz/run_fuzzers.sh [SECONDS_PER_FUZZER] [HARNESS...]
#     SECONDS_PER_FUZZER  default 600 (the issue's "at least 10 minutes each")
#     HARNESS             default all: scene_json openscad_csg mit6837 mesh spans_protocol
#                         span_algebra
#   Environment: BUILD (default build/fuzz), WORK (default BUILD/fuzz-work), JOBS (parallel
#   fuzzers, default 2), MERGE=1 to fold the new inputs back into tests/fuzz/corpus/<harness>/
#   (minimized: only inputs that add coverage).
#
# Crashes are written to WORK/<harness>/crashes/ (crash-*, leak-*, timeout-*, oom-*); copy
# each into tests/fuzz/corpus/<harness>/ once fixed, so the CTest replay keeps it fixed. The
# last line printed per harness is its summary: "harness: N execs in S s, K crash files".
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-600}
shift || true
harnesses=("$@")
((${#harnesses[@]})) || harnesses=(scene_json openscad_csg mit6837 mesh spans_protocol span_algebra)
build=${BUILD:-build/fuzz}
work=${WORK:-$build/fuzz-work}
jobs=${JOBS:-2}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

CXX=clang++ CC=clang cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCSGRT_BUILD_FUZZERS=ON -DCSGRT_SANITIZE=address,undefined -DCSGRT_BUILD_REFERENCE=OFF \
  -DCSGRT_BUILD_EXAMPLES=OFF "${launcher[@]}" >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("csgrt_fuzz_$h"); done
cmake --build "$build" -j 2 --target "${targets[@]}"

run_one() {
  local h=$1 dir="$work/$1"
  mkdir -p "$dir/corpus" "$dir/crashes"
  cp -n tests/fuzz/corpus/"$h"/* "$dir/corpus/" 2>/dev/null || true
  # -rss_limit_mb and -timeout turn "eats memory" and "hangs" into findings, like crashes.
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp" \
    "$build/tests/fuzz/csgrt_fuzz_$h" "$dir/corpus" -max_total_time="$seconds" -rss_limit_mb=2048 \
    -timeout=10 -max_len=8192 -print_final_stats=1 -artifact_prefix="$dir/crashes/" \
    >"$dir/log.txt" 2>&1 || true
  local execs crashes
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/log.txt" | grep -o '[0-9]*$' || echo "?")
  crashes=$(find "$dir/crashes" -type f | wc -l)
  echo "$h: $execs execs in $seconds s, $crashes crash files (log: $dir/log.txt)"
  if [ "${MERGE:-0}" = 1 ]; then
    "$build/tests/fuzz/csgrt_fuzz_$h" -merge=1 tests/fuzz/corpus/"$h" "$dir/corpus" >/dev/null 2>&1 || true
  fi
}

running=0
for h in "${harnesses[@]}"; do
  run_one "$h" &
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n
    running=$((running - 1))
  fi
done
wait
