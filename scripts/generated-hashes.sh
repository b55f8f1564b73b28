#!/bin/sh
# Prints "sha256  <model>/<file>" for every file rtigen generates, with its default
# options, from each models/*.rti: the table tests/golden/generated.sha256 holds.
# usage: scripts/generated-hashes.sh RTIGEN_EXE SOURCE_DIR WORK_DIR
# The models are given as paths relative to SOURCE_DIR, so the table does not depend
# on where the tree is checked out.
set -eu
rtigen=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$src"
for model in models/*.rti; do
  name=$(basename "$model" .rti)
  # without the commit in the stamp: the table holds from one commit to the next
  if ! "$rtigen" -q --stamp-without-commit "$model" -o "$work/$name" > "$work/$name.log" 2>&1; then
    cat "$work/$name.log" >&2
    echo "generated-hashes: rtigen failed on $model" >&2
    exit 1
  fi
done
cd "$work"
find . -mindepth 2 -type f | sed 's|^\./||' | LC_ALL=C sort | while read -r f; do
  sha256sum "$f"
done
