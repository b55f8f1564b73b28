#!/bin/sh
# check_embedded.sh DIR: compiles every generated solver file in DIR with the strict
# host C89 flags (with and without OpenMP) and for a Cortex-M7, and checks that the
# objects reference no heap or stdio function.
set -eu
dir=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$dir"
for f in *.c; do
  case "$f" in *_interface.c|example_*.c) continue ;; esac
  gcc -std=c89 -pedantic-errors -Wall -Wextra -Werror -O2 -c "$f" -o "$tmp/host.o"
  gcc -std=c89 -pedantic-errors -Wall -Wextra -Werror -O2 -fopenmp -c "$f" -o "$tmp/omp.o"
  arm-none-eabi-gcc -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -std=c89 \
    -pedantic-errors -Werror -O2 -c "$f" -o "$tmp/arm.o"
  if nm -u "$tmp/host.o" | grep -E ' (malloc|calloc|realloc|free|printf|fprintf|puts|exit)$'; then
    echo "$f: uses the heap or stdio" >&2
    exit 1
  fi
  # mutable static data would show as .data/.bss symbols
  if nm "$tmp/host.o" | grep -E ' [bBdD] '; then
    echo "$f: defines mutable global or static data" >&2
    exit 1
  fi
  echo "$f: ok ($(arm-none-eabi-size "$tmp/arm.o" | tail -1 | awk '{print $1}') bytes of Cortex-M7 text)"
done
