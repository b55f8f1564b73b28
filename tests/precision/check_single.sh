#!/bin/sh
# check_single.sh DIR: every generated file in DIR (rtigen --precision single) compiles as
# strict C89 with no float -> double promotion and no implicit float conversion, on the
# host and for a Cortex-M4F (single-precision FPU only), and no Cortex-M4F object calls a
# double-precision helper (__aeabi_d*: software double arithmetic, comparisons,
# conversions) nor a double <math.h> function. Prints per file the Cortex-M4F text size
# and the functions it calls.
set -eu
dir=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# -O1: the warnings that need the optimiser's data flow (maybe-uninitialized) at a third of
# -O2's compile time; the double units' checks (tests/ocp/check_embedded.sh) cover -O2 and
# OpenMP, whose text the precision does not change
strict="-std=c89 -pedantic-errors -Wall -Wextra -Werror -Wdouble-promotion -Wfloat-conversion -O1"
m4f="-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb"
cd "$dir"
status=0
# report.json states the precision of every model and solver
if grep -q '"precision": "double"' report.json || ! grep -q '"precision": "single"' report.json; then
  echo "FAIL: report.json does not say single for every unit"
  status=1
fi
for f in *.c; do
  gcc $strict -c "$f" -o "$tmp/host.o"
  # the host-side descriptors take doubles by design (rtigen_interface.h), and the kit's
  # example is a host program (stdio; it prints through double casts): host only
  case "$f" in *_interface.c|example_*.c) echo "$f: host ok"; continue ;; esac
  arm-none-eabi-gcc $m4f $strict -c "$f" -o "$tmp/m4f.o"
  helpers=$(arm-none-eabi-nm -u "$tmp/m4f.o" | awk '$2 ~ /^__aeabi_d/ {print $2}' | tr '\n' ' ')
  calls=$(arm-none-eabi-objdump -dr "$tmp/m4f.o" | grep -c "R_ARM_THM_CALL.*__aeabi_d" || true)
  if [ -n "$helpers" ]; then
    echo "FAIL: $f calls $calls double-precision helpers on the Cortex-M4F: $helpers"
    status=1
  fi
  libm_double=$(arm-none-eabi-nm -u "$tmp/m4f.o" | awk '{print $2}' |
    grep -E '^(sin|cos|tan|asin|acos|atan|atan2|exp|log|pow|sqrt|tanh|sinh|cosh|fabs|floor|ceil)$' |
    tr '\n' ' ' || true)
  if [ -n "$libm_double" ]; then
    echo "FAIL: $f calls double <math.h> functions: $libm_double"
    status=1
  fi
  echo "$f: $([ -z "$helpers$libm_double" ] && echo ok || echo FAILED), Cortex-M4F text $(arm-none-eabi-size "$tmp/m4f.o" | tail -1 | awk '{print $1}') B," \
       "__aeabi_d* call sites $calls, libm: $(arm-none-eabi-nm -u "$tmp/m4f.o" | awk '{print $2}' | grep -v '^mem' | tr '\n' ' ')"
done
exit $status
