#!/usr/bin/env bash
# make demo: generate the paper's vehicle model and the standard solvers, print the
# generator's reports, and run the closed-loop solver tests' scenarios once.
set -euo pipefail
build=${1:-build}
out=${2:-out}
rtigen="$build/generator/cli/rtigen"
mkdir -p "$out"
for m in vehicle vehicle_mhe pendulum crane; do
  "$rtigen" "models/$m.rti" -o "$out/$m"
done
echo
echo "generated C is in $out/; report: $out/vehicle/report.json"
if [ -x "$build/tests/ocp/bench_rti" ]; then
  echo
  echo "closed-loop RTI timings (pendulum swing-up, crane), from $build/tests/ocp/bench_rti:"
  "$build/tests/ocp/bench_rti" "$out/bench_rti.json"
fi
