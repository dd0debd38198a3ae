# Thin wrapper over CMake. Every target installs missing Debian packages first (scripts/install-deps).
BUILD_DIR ?= build
MAKEFLAGS += --no-print-directory
JOBS ?= $(shell nproc)
# Debian's interpreter: numpy, matplotlib and pytest come from Debian packages (not pyenv/pip).
PYTHON ?= /usr/bin/python3
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE=$(PYTHON) -DPYTHON_EXECUTABLE=$(PYTHON)

.PHONY: all deps configure build test web web-test web-test-run web-screenshots demo bench table1 maps sanitize fuzz soak operator-study static-core mcu-check float-drift plc-check clean

all: build

deps:
	@INSHAPE_BUILD_DIR=$(BUILD_DIR) bash scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD_DIR) $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The web tests run too when the browser toolchain is there (scripts/install-deps installs it).
test: build
	@ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)
	@if [ -f /usr/share/emscripten/cmake/Modules/Platform/Emscripten.cmake ] && command -v chromium >/dev/null; then \
	  $(MAKE) web-test-run; else echo "test: emscripten or chromium missing: web tests skipped"; fi

# The WebAssembly module and the web pages in $(BUILD_DIR)/web (docs/web.md; scripts/build-web).
web: deps
	@JOBS=$(JOBS) bash scripts/build-web $(BUILD_DIR) module

# The module's node tests (against the native CLI), the gtest subset under node, the browser tests.
web-test: build
	@$(MAKE) web-test-run
web-test-run:
	@JOBS=$(JOBS) bash scripts/build-web $(BUILD_DIR) all
	@bash scripts/web-test $(BUILD_DIR)
# The same, with the browser tests' screenshots written to docs/images (the README's pictures).
web-screenshots: build
	@INSHAPE_SCREENSHOT_DIR=$(CURDIR)/docs/images $(MAKE) web-test-run

table1: build
	@$(BUILD_DIR)/bin/inshape_fit_zv_zo $(CURDIR)
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# Regenerates the shipped solution maps of the SI-ZO / SI / UM-SI designer (src/design/design_maps.inc,
# src/design/maps.hpp) with the multi-start designer over the whole grid and at the anchors of
# scripts/design_map_anchors.csv, then rebuilds (408 s on 2 cores at load ~8 on 2026-12-14, docs/performance.md).
maps: build
	@$(BUILD_DIR)/bin/inshape_make_design_maps --anchors $(CURDIR)/scripts/design_map_anchors.csv $(CURDIR) $(JOBS)
	@cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	@$(BUILD_DIR)/bin/01_crane_shapers
	@echo
	@echo "Writing the report (every figure of the paper, recomputed):"
	@PYTHONPATH=$(BUILD_DIR)/python MPLBACKEND=Agg $(PYTHON) -m inshape.reproduce --out report

bench: build
	@$(BUILD_DIR)/bin/inshape_bench

# Realistic operator traces through each change policy: the tables of docs/operator-input.md.
operator-study: build
	@$(BUILD_DIR)/bin/inshape_operator_study --doc docs/operator-input.md

# 1e9 samples (~12 days at 1 kHz) of random jogging through the operator filter, position against
# a reference built from the command alone; progress every 10 %, stops after SOAK_SECONDS.
SOAK_SAMPLES ?= 1e9
SOAK_SECONDS ?= 1800
# ... then the property tests at scale (docs/reliability.md): SOAK_MODES random modes x every
# closed-form family, SOAK_DESIGNS of each named design (solver-based), within SOAK_PROPERTY_SECONDS.
SOAK_MODES ?= 1e6
SOAK_DESIGNS ?= 200
SOAK_PROPERTY_SECONDS ?= 1800
# ... first the maneuver campaign (issue 21, tests/test_maneuvers.cpp) at SOAK_MANEUVERS random
# operator sequences on every core (1e7: ~2.4e3 s of CPU, docs/performance.md).
SOAK_MANEUVERS ?= 1e7
soak: build
	@INSHAPE_MANEUVERS=$(SOAK_MANEUVERS) $(BUILD_DIR)/bin/test_maneuvers
	@$(BUILD_DIR)/bin/inshape_soak --samples $(SOAK_SAMPLES) --seconds $(SOAK_SECONDS)
	@$(BUILD_DIR)/bin/inshape_soak_properties --modes $(SOAK_MODES) --designs $(SOAK_DESIGNS) --seconds $(SOAK_PROPERTY_SECONDS)

# One clang build serves both reliability checks (one full build fewer in CI): the whole C++ test
# suite under AddressSanitizer + UndefinedBehaviorSanitizer (with libFuzzer's coverage
# instrumentation, which changes no behaviour), then the CLI under valgrind's leak checker; `make fuzz`
# builds the libFuzzer targets in the same tree.
SANITIZE_DIR ?= build-sanitize
FUZZ_DIR ?= $(SANITIZE_DIR)
SANITIZE_FLAGS = -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DINSHAPE_FUZZ=ON -DINSHAPE_SANITIZE=fuzzer-no-link,address,undefined \
  -DINSHAPE_BUILD_PYTHON=OFF -DINSHAPE_BUILD_BENCH=OFF -DINSHAPE_BUILD_EXAMPLES=OFF
sanitize: deps
	@cmake -S . -B $(SANITIZE_DIR) $(SANITIZE_FLAGS) > $(SANITIZE_DIR).configure.log 2>&1 || (cat $(SANITIZE_DIR).configure.log; exit 1)
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir $(SANITIZE_DIR) --output-on-failure -j $(JOBS) -E package_consumer
	@valgrind --quiet --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=3 \
	  $(BUILD_DIR)/bin/inshape design si-zo --insensitivity 0.06 --json > /dev/null
	@echo "sanitize: ASan+UBSan test suite and valgrind CLI run clean"

# libFuzzer smoke runs (clang): FUZZ_SECONDS per target, seed corpus in fuzz/corpus/.
FUZZ_SECONDS ?= 30
FUZZ_TARGETS = design_spec velocity_csv impulses filter
fuzz: deps
	@cmake -S . -B $(FUZZ_DIR) $(SANITIZE_FLAGS) > $(FUZZ_DIR).configure.log 2>&1 || (cat $(FUZZ_DIR).configure.log; exit 1)
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_DIR)/corpus/$$t && \
	  $(FUZZ_DIR)/bin/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -artifact_prefix=$(FUZZ_DIR)/crash-$$t- \
	    $(FUZZ_DIR)/corpus/$$t fuzz/corpus/$$t 2> $(FUZZ_DIR)/fuzz_$$t.log || { tail -40 $(FUZZ_DIR)/fuzz_$$t.log; exit 1; }; \
	  echo "fuzz_$$t: $$(grep -c . $(FUZZ_DIR)/fuzz_$$t.log) log lines, no crash in $(FUZZ_SECONDS) s"; \
	done

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log $(SANITIZE_DIR) $(SANITIZE_DIR).configure.log $(FUZZ_DIR) $(FUZZ_DIR).configure.log

# inshape::core as a static library, the way a controller links it: no NLopt, Boost or JSON
# symbol in it (nm), and the command built on static libraries works.
STATIC_DIR ?= build-static
static-core: deps
	@cmake -S . -B $(STATIC_DIR) -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF -DINSHAPE_BUILD_TESTS=OFF \
	  -DINSHAPE_BUILD_BENCH=OFF -DINSHAPE_BUILD_PYTHON=OFF -DINSHAPE_BUILD_EXAMPLES=OFF > $(STATIC_DIR).configure.log 2>&1 \
	  || (cat $(STATIC_DIR).configure.log; exit 1)
	@cmake --build $(STATIC_DIR) -j $(JOBS) --target inshape_core inshape_cli
	@cmake -DLIBRARY=$(STATIC_DIR)/lib/libinshape_core.a -P tests/package/core_symbols.cmake
	@$(STATIC_DIR)/bin/inshape design zv-zo:fit --json > /dev/null && echo "static inshape: ok"

# The exported C filters cross-compiled for Cortex-M4F and M7 (arm-none-eabi-gcc + newlib) and run
# under qemu-system-arm (mps2-an386 / mps2-an500, semihosting), bit-identical to the host and to
# `inshape shape`; reports instructions per step, flash, RAM, stack (scripts/mcu-check) and fails
# when one exceeds the bound NAME.h states. Not in CI (the QEMU runs take minutes); MCU_CONFIGS
# picks configurations, MCU_CHECK_FLAGS=--compile-only skips QEMU, --costs measures the constants
# of the header's cost model (src/export/cost_model.cpp).
MCU_CONFIGS ?=
MCU_CHECK_FLAGS ?=
mcu-check: build
	@INSHAPE_MCU=1 INSHAPE_BUILD_DIR=$(BUILD_DIR) bash scripts/install-deps
	@BUILD_DIR=$(BUILD_DIR) bash scripts/mcu-check $(MCU_CHECK_FLAGS) $(MCU_CONFIGS)

# `export --precision float` against the double filter on 1e9 samples of random maneuvers
# (tests/float_drift.cpp; minutes per configuration, not in CI). FLOAT_DRIFT_SAMPLES, FLOAT_DRIFT_CONFIGS
# (zvzo-1ms estop-10ms clamp-10ms hoist-4ms) pick the run.
FLOAT_DRIFT_SAMPLES ?= 1e9
FLOAT_DRIFT_CONFIGS ?=
float-drift: build
	@$(BUILD_DIR)/bin/float_drift $(FLOAT_DRIFT_SAMPLES) $(FLOAT_DRIFT_CONFIGS)

# The exported Structured Text compiled by MatIEC (the IEC 61131-3 compiler of Beremiz / OpenPLC)
# and run, bit-identical to the exported C and to `inshape shape` (scripts/plc-check). MatIEC is not
# a Debian package and not in CI: MATIEC=/path/to/a/matiec/build (iec2c and lib/C); unset, the
# check says so and skips. PLC_CONFIGS picks configurations.
PLC_CONFIGS ?=
plc-check: build
	@BUILD_DIR=$(BUILD_DIR) bash scripts/plc-check $(PLC_CONFIGS)
