#!/bin/sh
# check_package.sh MODE BUILD SOURCE WORK: rtigen as another project takes it in.
#   install       cmake --install BUILD into WORK/prefix (the fixture of the others)
#   find_package  the consumer against WORK/prefix: configure, build, run
#   subdirectory  the consumer with add_subdirectory(SOURCE): configure, build, run; no
#                 rtigen test in its ctest, no build type forced into its cache
#   cortex_m7     the consumer with the installed Cortex-M7 toolchain file (generator
#                 from the host install, the solver library for the target), through
#                 find_package and add_subdirectory, and the generated kit of
#                 models/vehicle_nmpc.rti configured and built with it
set -eu
mode=$1 build=$2 src=$3 work=$4
prefix="$work/prefix"
launch=""
command -v ccache > /dev/null && launch="-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
command -v ninja > /dev/null && launch="$launch -G Ninja"
consumer="$src/tests/package/consumer"
case "$mode" in
  install)
    rm -rf "$prefix"
    cmake --install "$build" --prefix "$prefix" > "$work/install.log"
    for f in bin/rtigen bin/rtigen-sim bin/rtigen-qp lib/cmake/rtigen/rtigenConfig.cmake \
             lib/cmake/rtigen/rtigenConfigVersion.cmake lib/cmake/rtigen/RtigenAddSolver.cmake \
             lib/cmake/rtigen/toolchains/cortex-m7.cmake; do
      [ -e "$prefix/$f" ] || { echo "not installed: $f" >&2; exit 1; }
    done
    "$prefix/bin/rtigen" --version ;;
  find_package)
    b="$work/find_package"; rm -rf "$b"
    cmake -S "$consumer" -B "$b" -DCMAKE_PREFIX_PATH="$prefix" $launch > "$b.log"
    cmake --build "$b" >> "$b.log"
    "$b/consumer"
    "$b/consumer_single" ;;
  subdirectory)
    b="$work/subdirectory"; rm -rf "$b"
    cmake -S "$consumer" -B "$b" -DCONSUMER_RTIGEN_SOURCE="$src" $launch > "$b.log"
    if grep -q '^CMAKE_BUILD_TYPE:STRING=.' "$b/CMakeCache.txt"; then
      echo "rtigen set the consumer's build type" >&2; exit 1
    fi
    grep -q '^RTIGEN_BUILD_TESTS:BOOL=OFF' "$b/CMakeCache.txt" || { echo "tests on" >&2; exit 1; }
    cmake --build "$b" >> "$b.log"
    n=$(cd "$b" && ctest -N | sed -n 's/^Total Tests: //p')
    [ "$n" = 0 ] || { echo "the consumer's ctest lists $n tests" >&2; exit 1; }
    "$b/consumer" ;;
  cortex_m7)
    tc="$prefix/lib/cmake/rtigen/toolchains/cortex-m7.cmake"
    b="$work/cortex_m7"; rm -rf "$b" "$b-kit" "$b-sub" "$work/kit"
    cmake -S "$consumer" -B "$b" -DCMAKE_TOOLCHAIN_FILE="$tc" -Drtigen_DIR="$prefix/lib/cmake/rtigen" \
      $launch > "$b.log"
    cmake --build "$b" >> "$b.log"
    arm-none-eabi-objdump -f "$b/libmass_ctrl.a" | grep -q 'elf32-littlearm'
    "$prefix/bin/rtigen" "$src/models/vehicle_nmpc.rti" -q -o "$work/kit"
    cmake -S "$work/kit" -B "$b-kit" -DCMAKE_TOOLCHAIN_FILE="$tc" $launch > "$b-kit.log"
    cmake --build "$b-kit" --target vehicle_nmpc >> "$b-kit.log"
    arm-none-eabi-objdump -f "$b-kit/libvehicle_nmpc.a" | grep -q 'elf32-littlearm'
    # the same through add_subdirectory: the cross build takes the host's generator
    cmake -S "$consumer" -B "$b-sub" -DCMAKE_TOOLCHAIN_FILE="$tc" -DCONSUMER_RTIGEN_SOURCE="$src" \
      -DRTIGEN_HOST_GENERATOR="$prefix/bin/rtigen" $launch > "$b-sub.log"
    cmake --build "$b-sub" >> "$b-sub.log"
    arm-none-eabi-objdump -f "$b-sub/libmass_ctrl.a" | grep -q 'elf32-littlearm'
    echo "Cortex-M7: $(arm-none-eabi-size -t "$b-kit/libvehicle_nmpc.a" | tail -1 | awk '{print $1}') bytes of text (vehicle_nmpc)" ;;
  *) echo "unknown mode $mode" >&2; exit 2 ;;
esac
