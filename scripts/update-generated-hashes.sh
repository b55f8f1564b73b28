#!/bin/sh
# Refreshes tests/golden/generated.sha256 after a change that is meant to alter the
# generated C (run from the top of the tree after building; BUILD defaults to build).
# Review `git diff tests/golden/generated.sha256`: the files listed there are the ones
# the change altered.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
case $build in /*) ;; *) build=$top/$build ;; esac
rtigen=$build/generator/cli/rtigen
[ -x "$rtigen" ] || { echo "no $rtigen: build first (make build)" >&2; exit 1; }
work=$build/golden-update
"$top/scripts/generated-hashes.sh" "$rtigen" "$top" "$work" > "$top/tests/golden/generated.sha256"
rm -rf "$work"
echo "updated tests/golden/generated.sha256 ($(wc -l < "$top/tests/golden/generated.sha256") files)"
