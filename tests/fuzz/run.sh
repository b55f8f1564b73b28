#!/usr/bin/env bash
# `make fuzz FUZZ_SECONDS=N`: builds the libFuzzer drivers (the `fuzz` preset, build-fuzz/)
# and runs each for N seconds, one after the other, at nice 10. A crash, a hang (one input
# over FUZZ_TIMEOUT seconds), a leak or a broken promise (fuzz_check.hpp) stops that driver
# with its input in build-fuzz/fuzz-artifacts/<driver>/; the script then exits 1. The
# corpus each run grows is kept in build-fuzz/fuzz-corpus/<driver>/ for the next run.
set -euo pipefail
seconds=${1:-60}
drivers=${FUZZ_DRIVERS:-dsl scenario qp}
timeout=${FUZZ_TIMEOUT:-10}
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$root/build-fuzz
cd "$root"

launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake --preset fuzz "${launcher[@]}" > /dev/null
targets=()
for d in $drivers; do targets+=("fuzz_$d"); done
cmake --build "$build" --target "${targets[@]}"

failed=()
for d in $drivers; do
  exe=$build/tests/fuzz/fuzz_$d
  read -r -a seeds < "$exe.seeds"
  corpus=$build/fuzz-corpus/$d
  artifacts=$build/fuzz-artifacts/$d
  log=$build/fuzz-logs/$d.log
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  echo "fuzz: $d for ${seconds}s (log: ${log#$root/})"
  if nice -n 10 "$exe" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$artifacts/" \
       "$corpus" "$root/tests/fuzz/regressions/$d" "${seeds[@]}" > "$log" 2>&1; then
    grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$log" | tr '\n' ' ' || true
    echo "cov: $(grep -oE 'cov: [0-9]+' "$log" | tail -1 | cut -d' ' -f2), corpus: $(ls "$corpus" | wc -l) files"
  else
    echo "fuzz: $d FAILED: see $log and $artifacts/ (keep the input in tests/fuzz/regressions/$d/)"
    grep -E "^==[0-9]+==ERROR|runtime error|broken promise|ALARM|uncaught|out-of-memory" "$log" | head -5 || true
    failed+=("$d")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in: ${failed[*]}"
  exit 1
fi
