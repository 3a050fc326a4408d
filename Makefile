# The two commands of the README: `make demo` and `make test`. Both install missing Debian
# packages, configure a Release build in build/ and build it first.
BUILD      ?= build
JOBS       ?= $(shell nproc)
WERROR     ?= OFF
CMAKE_ARGS ?=
DEMO_CASE  ?= cases/lab/dambreak/case.toml
DEMO_OUT   ?= out/dambreak

.PHONY: all deps configure build demo test unit verification nightly bench asan format clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DFRANA_WERROR=$(WERROR) $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/frana info $(DEMO_CASE)
	$(BUILD)/frana prepare $(DEMO_CASE) -o $(DEMO_OUT)
	@echo "demo: open $(DEMO_OUT)/initial.vtu in ParaView"

test: build
	cd $(BUILD) && ctest -LE nightly --output-on-failure -j $(JOBS)

unit: build
	cd $(BUILD) && ctest -L unit --output-on-failure -j $(JOBS)

verification: build
	cd $(BUILD) && ctest -L verification --output-on-failure

nightly: build
	cd $(BUILD) && ctest -L nightly --output-on-failure

bench: build
	$(BUILD)/bench/frana_bench_mesh
	$(BUILD)/bench/frana_bench_solvers
	$(BUILD)/bench/frana_bench_step

# Unit tests under AddressSanitizer + UndefinedBehaviorSanitizer, in a Debug build of its own.
asan: deps
	@cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DFRANA_SANITIZE=ON \
	  -DFRANA_BUILD_BENCH=OFF -DFRANA_WERROR=$(WERROR) >/dev/null
	@cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=fast_unwind_on_malloc=0 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp:print_suppressions=0 \
	  ctest -L unit --output-on-failure -j $(JOBS)

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) build-asan
