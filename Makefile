# Thin wrapper over CMake. Every target installs missing Debian packages first (scripts/install-deps).
BUILD_DIR ?= build
MAKEFLAGS += --no-print-directory
JOBS ?= $(shell nproc)
# Debian's interpreter: numpy, matplotlib and pytest come from Debian packages (not pyenv/pip).
PYTHON ?= /usr/bin/python3
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE=$(PYTHON) -DPYTHON_EXECUTABLE=$(PYTHON)

.PHONY: all deps configure build test demo bench table1 clean

all: build

deps:
	@bash scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD_DIR) $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

table1: build
	@$(BUILD_DIR)/bin/inshape_fit_zv_zo $(CURDIR)
	@cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	@$(BUILD_DIR)/bin/01_crane_shapers
	@echo
	@echo "Writing the report (every figure of the paper, recomputed):"
	@PYTHONPATH=$(BUILD_DIR)/python MPLBACKEND=Agg $(PYTHON) -m inshape.reproduce --out report

bench: build
	@$(BUILD_DIR)/bin/inshape_bench

clean:
	@rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log
