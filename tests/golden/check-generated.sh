#!/bin/sh
# The golden test: regenerates every model of models/ and compares the hash of each
# generated file with the committed table generated.sha256.
# usage: check-generated.sh RTIGEN_EXE SOURCE_DIR WORK_DIR
set -eu
rtigen=$1
src=$2
work=$3
table=$src/tests/golden/generated.sha256
"$src/scripts/generated-hashes.sh" "$rtigen" "$src" "$work/out" > "$work/now.sha256"
if ! diff -u "$table" "$work/now.sha256" > "$work/diff.txt"; then
  cat "$work/diff.txt"
  cat >&2 <<MSG

The generated files differ from tests/golden/generated.sha256 (lines with - are the
table, + the output now; the files are in $work/out).
If the change is meant to alter the generated C (a new version stamp, a fix in an
emitter or a kernel), refresh the table with scripts/update-generated-hashes.sh and
commit it with the change, saying in the message why the output changed. After a
merge of branches that each changed the output, the table is refreshed once on the
merged tree. Otherwise the change altered the output by mistake.
MSG
  exit 1
fi
echo "all $(wc -l < "$table") generated files match tests/golden/generated.sha256"
