# Front door: every target installs what it needs (Debian packages), configures and builds.
#   make run    the main job: reproduce the paper (claims table and figures) into out/
#   make test   every test (C++ unit/physics tests, CLI tests, README snippets)
#   make bench  benchmarks (speed, memory, peers); never part of `make test`
#   make bench-large  the opt-in large case: n = 10^6 hard wall
#   make build  configure and build only
#   make format / make format-check   clang-format the C++ files / check them (CI runs the check)
PYTHON ?= /usr/bin/python3
PRESET ?= release
BUILD_DIR := build

# Debian packages the build, the tests and the benchmarks need.
DEPS := cmake ninja-build g++ liblapack-dev liblapacke-dev libcli11-dev libfmt-dev \
        nlohmann-json3-dev libgtest-dev libgmock-dev python3 python3-pytest \
        python3-dev pybind11-dev python3-numpy python3-matplotlib clang-format

.PHONY: all deps build test run bench bench-large clean format format-check

all: build

deps:
	@scripts/install-deps.sh $(DEPS)

$(BUILD_DIR)/build.ninja:
	cmake --preset $(PRESET)

build: deps $(BUILD_DIR)/build.ninja
	cmake --build --preset $(PRESET)

test: build
	ctest --preset $(PRESET)

run: build
	$(BUILD_DIR)/restitution reproduce --out out

# The scipy peer needs numpy and scipy; LAMMPS (package lammps) is used when installed.
BENCH_DEPS := python3-numpy python3-scipy

bench: build
	@scripts/install-deps.sh $(BENCH_DEPS)
	$(PYTHON) bench/bench.py --exe $(BUILD_DIR)/restitution

bench-large: build
	$(PYTHON) bench/bench.py --exe $(BUILD_DIR)/restitution --sizes 1000000 --repeat 1 \
	  --peers-n 0 --spectrum-n 0 --md-sizes "" --load-sizes ""

format: deps
	scripts/format.sh

format-check: deps
	scripts/format.sh --check

clean:
	rm -rf $(BUILD_DIR)
