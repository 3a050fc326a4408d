# The two commands of the README: `make demo` and `make test`. Both install missing Debian
# packages, configure a Release build in build/ and build it first.
BUILD      ?= build
JOBS       ?= $(shell nproc)
WERROR     ?= OFF
CMAKE_ARGS ?=
DEMO_CASE  ?= cases/vajont/case.toml
DEMO_OUT   ?= out/vajont

.PHONY: all deps configure build demo test unit verification nightly bench asan format clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DFRANA_WERROR=$(WERROR) $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The Vajont case at its quick resolution: the slide, the lake and the wave in one run, then
# the maps. Builds only the frana executable (the tests are `make test`'s).
demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target frana
	$(BUILD)/frana run $(DEMO_CASE) -o $(DEMO_OUT) --threads $(JOBS)
	$(BUILD)/frana post $(DEMO_OUT)
	@echo "demo: maps (PNG, GeoTIFF) in $(DEMO_OUT)/post: overview.png, max_wave_height.png,"
	@echo "demo:   max_flow_height_rock.png, deposit_thickness.png, runup_profile.png, ..."
	@echo "demo: metrics in $(DEMO_OUT)/post/metrics.json, summary in $(DEMO_OUT)/post/report.md;"
	@echo "demo: the run's states in $(DEMO_OUT)/results.pvd (ParaView), its figures in $(DEMO_OUT)/summary.json"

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
	$(BUILD)/bench/frana_bench_step 20 0.01 1,2 0 2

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
