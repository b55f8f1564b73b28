#!/usr/bin/env bash
# Regenerates the README's two plots of the paper's scenario (seed 1) into docs/img/:
#   scripts/readme-figures.sh [BUILD_DIR]
# Runs rtigen-sim on scenarios/icy_obstacles.toml, plots the run with
# scripts/plot_scenario.py (Figures 2 and 3 of the paper) and copies the PNGs. The
# figures' table over 20 seeds comes from scripts/scenario-figures.py.
set -euo pipefail
build=${1:-build}
sim="$build/runtime/sim/rtigen-sim"
out=out/readme-figures
[ -x "$sim" ] || { echo "$sim is missing: run \`make build\` first" >&2; exit 1; }
mkdir -p "$out" docs/img
rc=0
"$sim" scenarios/icy_obstacles.toml --out "$out" --seed 1 -q || rc=$?
[ "$rc" -eq 0 ] || echo "warning: the scenario failed a success criterion (exit $rc)" >&2
/usr/bin/python3 scripts/plot_scenario.py "$out" scenarios/icy_obstacles.toml
cp "$out/figure2_trajectory.png" docs/img/icy_obstacles_trajectory.png
cp "$out/figure3_errors.png" docs/img/icy_obstacles_estimation.png
echo "docs/img/icy_obstacles_trajectory.png, docs/img/icy_obstacles_estimation.png"
