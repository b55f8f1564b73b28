# Thin wrapper around CMake: the README's two commands, `make demo` and `make test`.
BUILD ?= build
JOBS  ?= $(shell nproc)
OUT   ?= out

.PHONY: all deps configure build demo test bench embedded clean test-asan fuzz

all: build

deps:
	@scripts/install-deps.sh

# ccache (installed by deps) when it is there: a rebuild after a change, or a second tree,
# recompiles only what changed
LAUNCHER = $(if $(shell command -v ccache),-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(LAUNCHER) > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	@scripts/demo.sh $(BUILD) $(OUT)

test: build
	@cd $(BUILD) && ctest --output-on-failure -LE "bench|embedded" -j $(JOBS)

bench: build
	@cd $(BUILD) && ctest -L bench -V

# the Cortex-M tests: footprint, closed loops on QEMU (tests/embedded)
embedded: build
	@cd $(BUILD) && ctest --output-on-failure -L embedded

# The suite's fast folders with AddressSanitizer + UBSan (the `asan` preset, build-asan/;
# docs/testing.md says which folders and why). Not part of `make test`.
ASAN_FOLDERS ?= dsl;qp;sim;symbolic;cli;fuzz
# (the sanitized generator runs during the build too: the options apply there as well)
ASAN_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
test-asan: deps
	@cmake --preset asan $(LAUNCHER) "-DRTIGEN_TEST_FOLDERS=$(ASAN_FOLDERS)" > /dev/null
	@$(ASAN_ENV) cmake --build build-asan -j $(JOBS)
	@cd build-asan && $(ASAN_ENV) ctest --output-on-failure -LE "bench|embedded" -E "^memcheck\\." -j $(JOBS)

# libFuzzer on the three readers, FUZZ_SECONDS each (tests/fuzz/run.sh; needs clang).
FUZZ_SECONDS ?= 60
fuzz:
	@scripts/install-deps.sh fuzz
	@tests/fuzz/run.sh $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD) $(OUT)
