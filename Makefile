# Thin wrapper around CMake: the README's two commands, `make demo` and `make test`.
BUILD ?= build
JOBS  ?= $(shell nproc)
OUT   ?= out

.PHONY: all deps configure build demo test bench embedded clean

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

clean:
	rm -rf $(BUILD) $(OUT)
