# The instruction set the host's generated C and C kernels are compiled for.
#
# RTIGEN_ARCH (cache string):
#   generic  (default) the compiler's default target (x86-64: SSE2);
#   auto     x86-64-v3 (AVX2 + FMA, every x86 CPU since 2013) with FMA contraction,
#            when the compiler accepts it and the build machine runs it, else generic;
#   anything else: taken as the compiler flags themselves (e.g. "-march=native").
# Only C is affected: the generated code and the kernels, which is where the time goes;
# the C++ host code keeps the default. Contraction goes with the wider instructions:
# the generated units are compiled as ISO C90, where gcc otherwise keeps every multiply
# and add apart. Results then differ from a generic build in the last bits; a given
# build stays deterministic and independent of the thread count.
# generic is the default because the project's checks rely on valgrind (memcheck over
# the closed loops, callgrind for the stable instruction counts), and valgrind 3.19
# stops at some AVX encodings gcc emits (e.g. a register-to-register vmovq). The
# figures with auto are in the README, under Performance.
set(RTIGEN_ARCH "generic" CACHE STRING
    "Target ISA of the C code on the host: generic, auto, or compiler flags")

set(RTIGEN_ARCH_FLAGS "")
if(RTIGEN_ARCH STREQUAL "auto")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    set(probe "${CMAKE_BINARY_DIR}/CMakeFiles/rtigen_arch_probe.c")
    file(WRITE "${probe}"
      "int main(void) {\n"
      "  __builtin_cpu_init();\n"
      "  return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1;\n"
      "}\n")
    # the probe itself is compiled without the flags, so it runs on any x86-64 and
    # answers whether code built with them would
    try_run(arch_run arch_compiled "${CMAKE_BINARY_DIR}/CMakeFiles/rtigen_arch_probe"
            "${probe}")
    include(CheckCCompilerFlag)
    check_c_compiler_flag("-march=x86-64-v3" RTIGEN_HAS_X86_64_V3)
    if(arch_compiled AND arch_run EQUAL 0 AND RTIGEN_HAS_X86_64_V3)
      set(RTIGEN_ARCH_FLAGS -march=x86-64-v3 -ffp-contract=fast)
    endif()
  endif()
elseif(NOT RTIGEN_ARCH STREQUAL "generic")
  separate_arguments(RTIGEN_ARCH_FLAGS UNIX_COMMAND "${RTIGEN_ARCH}")
endif()
if(RTIGEN_ARCH_FLAGS)
  add_compile_options("$<$<COMPILE_LANGUAGE:C>:${RTIGEN_ARCH_FLAGS}>")
endif()
message(STATUS "rtigen: C code for the host compiled with: ${RTIGEN_ARCH_FLAGS}")
