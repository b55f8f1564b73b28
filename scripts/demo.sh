#!/usr/bin/env bash
# make demo: generate the paper's vehicle model and the standard solvers, print the
# generator's reports, run the paper's closed-loop scenario (scenarios/icy_obstacles.toml:
# NMPC + MHE, obstacles, friction jump) and print its figures (clearances, slack, mu
# error and settle distance, RMS estimation errors, Table 3 beside the paper's), plot
# Figures 2 and 3, and run the closed-loop solver tests' scenarios once.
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
sim="$build/runtime/sim/rtigen-sim"
if [ -x "$sim" ]; then
  echo
  echo "the paper's scenario: $sim scenarios/icy_obstacles.toml --out $out/icy_obstacles"
  rc=0
  "$sim" scenarios/icy_obstacles.toml --out "$out/icy_obstacles" || rc=$?
  echo "CSV log, summary.json: $out/icy_obstacles/ (exit status $rc)"
  if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
    /usr/bin/python3 scripts/plot_scenario.py "$out/icy_obstacles" scenarios/icy_obstacles.toml
  else
    echo "(no plots: Debian's python3-matplotlib is missing)"
  fi
fi
if [ -x "$build/tests/ocp/bench_rti" ]; then
  echo
  echo "closed-loop RTI timings (pendulum swing-up, crane), from $build/tests/ocp/bench_rti:"
  "$build/tests/ocp/bench_rti" "$out/bench_rti.json"
fi
