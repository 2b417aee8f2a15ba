#!/usr/bin/env bash
# Builds the fuzz preset (clang, libFuzzer, ASan + UBSan; tests/fuzz) and runs each fuzz target for
# a bounded time from its seed corpus (tests/fuzz/corpus/<target>/), two at a time; fails on any
# finding (a crash, an unexpected exception, a sanitizer report, a leak, an input slower than
# -timeout, memory beyond -rss_limit_mb) and prints each target's executions and corpus size.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]   (or FUZZ_SECONDS; default 60; FUZZ_JOBS: 2)
# New inputs and any finding's input go to build/fuzz/runs/<target>/ (corpus/, artifacts/, log);
# add a finding's input to the seed corpus once the reader is fixed (tests/fuzz/README.md).
#
# Cost, measured 2026-12-18 on the 2-core machine: the cold build of the preset (`rm -rf
# build/fuzz; CCACHE_DISABLE=1 scripts/fuzz.sh`, the core, engine interface and bench libraries and
# 8 executables) took 732 s of CPU (user + sys) under a load average of 15 to 23; `scripts/fuzz.sh
# 60` on the built tree took 128 s wall (4 targets x 60 s / 2 jobs, plus start-up). In CI
# (`bash .ci/run` on a fresh clone, 2 idle cores, no compiler cache) `scripts/fuzz.sh 30` took
# 291 s with its build, in a run of 1111 s in all (scripts/test.sh 578 s, the gcc sanitize build
# and its suites 132 s, the mutation check 110 s); CI now builds the core suites in this preset
# instead of the gcc sanitize build (.ci/run prints each step's time).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-${FUZZ_SECONDS:-60}}"
jobs="${FUZZ_JOBS:-2}"
case "$seconds" in '' | *[!0-9]*) echo "fuzz: SECONDS_PER_TARGET '$seconds' is not a whole number of seconds" >&2; exit 2 ;; esac
case "$jobs" in '' | *[!0-9]* | 0) echo "fuzz: FUZZ_JOBS '$jobs' is not a positive whole number" >&2; exit 2 ;; esac

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"

targets=(scene_toml config_toml batch_lines case_record)
bin=build/fuzz/tests/fuzz
runs=build/fuzz/runs
rm -rf "$runs"

# -timeout: a reader takes milliseconds on any input of -max_len bytes; 10 s is a hang.
# -rss_limit_mb: two targets under ASan in about 4 GB. -max_len: a scene, configuration, batch or
# record under 4 kB exercises every rule (the size bounds have their own tests).
run_target() {
  local name=$1 dir="$runs/$1"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  "$bin/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 -artifact_prefix="$dir/artifacts/" \
    "$dir/corpus" "tests/fuzz/corpus/$name" >"$dir/log" 2>&1 && echo 0 >"$dir/status" ||
    echo $? >"$dir/status"
}

for name in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_target "$name" &
done
wait

failed=0
printf '%-12s %12s %8s %12s  %s\n' target executions corpus new_inputs result
for name in "${targets[@]}"; do
  status=$(cat "$runs/$name/status")
  log="$runs/$name/log"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  added=$(sed -n 's/^stat::new_units_added: *//p' "$log" | tail -1)
  corpus=$(grep -o 'corp: [0-9]*' "$log" | tail -1 | sed 's/corp: //')
  result=ok
  if [ "$status" -ne 0 ]; then
    result="FINDING (exit $status): $(ls "$runs/$name/artifacts" | tr '\n' ' ')"
    failed=1
    echo "--- $name: $log (last 40 lines)" >&2
    tail -40 "$log" >&2
  fi
  printf '%-12s %12s %8s %12s  %s\n' "$name" "${execs:-?}" "${corpus:-?}" "${added:-?}" "$result"
done
if [ "$failed" -ne 0 ]; then
  echo "fuzz: findings above; reproduce one with $bin/fuzz_TARGET ARTIFACT" >&2
  exit 1
fi
echo "fuzz: no finding in ${#targets[@]} targets x ${seconds} s"
