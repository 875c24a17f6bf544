#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset, clang) and runs each for
# a bounded time:  fuzz/run.sh [SECONDS]   (default $FUZZ_SECONDS, else 60)
#
# Each target starts from its checked-in seeds (fuzz/corpus/<target>) and
# regressions (fuzz/regressions/<target>), copied to build/fuzz/scratch/<target>,
# so new inputs never land in the checked-in corpus. Crash, timeout, OOM and
# leak inputs go to build/fuzz/crashes/<target>/. One line per target goes to
# build/fuzz/stats.txt:
#   target=<name> seconds=<s> execs=<n> crashes=<k> corpus=<units>
# from libFuzzer's -print_final_stats. Exits 1 if any target crashed, 2 if
# the build failed. FUZZ_FLAGS adds libFuzzer flags (later ones win).
set -euo pipefail

budget=${1:-${FUZZ_SECONDS:-60}}
[[ $budget =~ ^[0-9]+$ && $budget -gt 0 ]] || { echo "fuzz/run.sh: SECONDS must be a positive integer" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build/fuzz
cd "$root"

cmake --preset fuzz >/dev/null
targets=()
available=$(cmake --build "$build" --target help)
for t in structure plan schedule dds; do
  # The DDS target exists only in a build with the fleet (TERMES_WITH_DDS).
  if grep -qw "fuzz_$t" <<<"$available"; then targets+=("$t"); fi
done
mkdir -p "$build/logs"
if ! cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}" >"$build/logs/build.log" 2>&1; then
  tail -n 40 "$build/logs/build.log" >&2
  echo "fuzz/run.sh: the fuzz build failed; see $build/logs/build.log" >&2
  exit 2
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
stats=$build/stats.txt
: >"$stats"
failed=0
for t in "${targets[@]}"; do
  scratch=$build/scratch/$t
  crashes=$build/crashes/$t
  log=$build/logs/$t.log
  rm -rf "$scratch" "$crashes"
  mkdir -p "$scratch" "$crashes"
  cp "fuzz/corpus/$t"/* "$scratch"/
  [ -d "fuzz/regressions/$t" ] && cp "fuzz/regressions/$t"/* "$scratch"/ 2>/dev/null || true
  echo "fuzz: $t for ${budget}s" >&2
  start=$(date +%s)
  status=0
  "$build/fuzz/fuzz_$t" -max_total_time="$budget" -print_final_stats=1 -rss_limit_mb=2048 \
    -timeout=10 -artifact_prefix="$crashes/" ${FUZZ_FLAGS:-} "$scratch" >"$log" 2>&1 || status=$?
  seconds=$(($(date +%s) - start))
  execs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$log" | tail -1)
  corpus=$(grep -o 'corp: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || true)
  # slow-unit files are reports, not failures.
  found=$(find "$crashes" -type f ! -name 'slow-unit-*' | wc -l)
  if [ "$status" -ne 0 ] && [ "$found" -eq 0 ]; then
    echo "fuzz: fuzz_$t exited with status $status and left no input; see $log" >&2
    found=1
  fi
  echo "target=$t seconds=$seconds execs=${execs:-0} crashes=$found corpus=${corpus:-0}" | tee -a "$stats"
  if [ "$found" -ne 0 ]; then
    failed=1
    echo "fuzz: $t crashed; inputs in $crashes, log in $log" >&2
  fi
done
exit $failed
