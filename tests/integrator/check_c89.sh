#!/bin/sh
# Compiles generated integrator units as strict C89 (gcc, with and without OpenMP) and
# for a Cortex-M7 (arm-none-eabi-gcc), and checks with nm that no object refers to the
# heap. Usage: check_c89.sh GENERATED_DIR INCLUDE_DIRS(colon-separated) PREFIX...
set -eu
gen=$1; incs=""; IFS_OLD=$IFS; IFS=:
for d in $2; do incs="$incs -I$d"; done
IFS=$IFS_OLD; shift 2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
strict="-std=c89 -pedantic-errors -Wall -Wextra -Werror"
status=0
for p in "$@"; do
  src="$gen/${p}_integrator.c"
  gcc $strict -O2 -I"$gen" $incs -c "$src" -o "$out/$p.o"
  gcc $strict -O2 -fopenmp -I"$gen" $incs -c "$src" -o "$out/$p.omp.o"
  echo "gcc c89 (and -fopenmp): $p ok"
  if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    arm-none-eabi-gcc -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb $strict -O2 \
      -I"$gen" $incs -c "$src" -o "$out/$p.arm.o"
    echo "arm-none-eabi-gcc cortex-m7: $p ok"
  else
    echo "arm-none-eabi-gcc not found"; status=1
  fi
  for o in "$out/$p".*o; do
    if nm "$o" | grep -E ' U (malloc|calloc|realloc|free|printf|puts|exit|abort)$'; then
      echo "FAIL: $o refers to the heap or stdio"; status=1
    fi
    if nm "$o" | grep -E ' [BbDd] '; then
      echo "FAIL: $o has mutable static data"; status=1
    fi
  done
  arm_size=$(arm-none-eabi-size "$out/$p.arm.o" | tail -1)
  echo "  size (text data bss dec): $arm_size"
done
exit $status
