#!/bin/sh
# check_kit.sh RTIGEN MODEL WORK: the generated folder of MODEL as a user gets it, built
# from the folder alone: with only its CMakeLists.txt (host), with only its Makefile
# (host, then `make lib` with arm-none-eabi-gcc for a Cortex-M7), and its examples run:
# every sample prints a known status and finite numbers, most samples are solved.
set -eu
rtigen=$1 model=$2 work=$3
name=$(basename "$model" .rti)
w="$work/$name"
rm -rf "$w"
mkdir -p "$w"
"$rtigen" "$model" -q -o "$w/gen"
launch=""
command -v ccache > /dev/null && launch="-DCMAKE_C_COMPILER_LAUNCHER=ccache"

# The example's output: "sample K <name> <numbers> status S" per sample, then
# "solved S of N samples".
check_run() {
  out="$1.out"
  "$1" > "$out"
  awk -v ex="$1" '
    /^sample / {
      n++
      if ($(NF - 1) != "status") { print ex ": no status: " $0; bad = 1 }
      s = $NF
      if (s !~ /^(solved|qp_iteration_limit|qp_failed_kept_previous_plan|integrator_failed|nan_input|bad_argument|not_prepared|implausible_input)$/) {
        print ex ": unknown status " s; bad = 1
      }
      for (i = 3; i < NF - 1; i++)
        if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/ && $i != "u0" && $i != "x_est0" && $i != "error") {
          print ex ": not a finite number: " $i " in " $0; bad = 1
        }
      if (s == "solved") solved++
    }
    /^solved / { total_line = $0; said = $2 }
    END {
      if (n < 10) { print ex ": only " n " samples"; bad = 1 }
      if (said != solved) { print ex ": the summary says " said ", the lines " solved; bad = 1 }
      if (solved < 0.8 * n) { print ex ": only " solved " of " n " samples solved"; bad = 1 }
      if (!bad) print ex ": " total_line
      exit bad
    }' "$out"
}

# 1. only the CMakeLists.txt
cp -r "$w/gen" "$w/cmake_only"
rm "$w/cmake_only/Makefile"
cmake -S "$w/cmake_only" -B "$w/cmake_only/build" $launch > "$w/cmake.log"
cmake --build "$w/cmake_only/build" >> "$w/cmake.log"
for e in "$w"/cmake_only/build/example_*; do
  if [ -x "$e" ]; then check_run "$e"; fi
done

# 2. only the Makefile, host, with CFLAGS overridden
cp -r "$w/gen" "$w/make_only"
rm "$w/make_only/CMakeLists.txt"
(cd "$w/make_only" && make CFLAGS="-O0 -std=c89 -pedantic-errors" > "$w/make.log")
for e in "$w"/make_only/example_*; do
  case "$e" in *.c|*.o|*.out) continue ;; esac
  if [ -x "$e" ]; then check_run "$e"; fi
done

# 3. the Makefile with the Cortex-M7 cross compiler: the libraries only
(cd "$w/make_only" && make clean > /dev/null &&
  make lib CC=arm-none-eabi-gcc AR=arm-none-eabi-ar \
    CFLAGS="-O0 -std=c89 -pedantic-errors -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb" \
    > "$w/arm.log")
for a in "$w"/make_only/lib*.a; do
  arm-none-eabi-objdump -f "$a" | grep -q elf32-littlearm || { echo "$a: not for ARM" >&2; exit 1; }
done
echo "$name: kit built with CMake and make (host), make lib (Cortex-M7): $(ls "$w"/make_only/lib*.a | wc -l) libraries"
