# Front door: every target installs what it needs (Debian packages), configures and builds.
#   make run    the main job: reproduce the paper (claims table and figures) into out/
#   make test   the release suite (ctest: C++ unit/physics tests, CLI, Python, README snippets,
#               Slurm): what a newcomer runs to check an install
#   make check  everything CI runs: make test and the long suites (reproduce's verdicts idle and
#               loaded, the pip build of the package: ctest label "long"), test-sanitize, fuzz-smoke
#   make test-release   the release suite (the same as make test)
#   make test-slurm     the sweep's job scripts under a real one-node Slurm (part of test-release)
#   make test-sanitize  the unit tests and the CLI's bad-input, signal, checkpoint and sweep tests
#               under AddressSanitizer + UndefinedBehaviorSanitizer (build-sanitize/)
#   make fuzz   the libFuzzer harnesses (clang-14) for FUZZ_SECONDS each; fuzz-smoke: 30 s each
#   make bench  benchmarks (speed, memory, peers); never part of `make test`
#   make bench-large  the opt-in large cases: n = 10^6 (modes), convolution to n = 10^7, and the
#               far field's peak memory at n = 10^8 (far_field_probe, ~15 GB; ~1 h in all)
#   make build  configure and build only
#   make format / make format-check   clang-format the C++ files / check them (CI runs the check)
PYTHON ?= /usr/bin/python3
PRESET ?= release
BUILD_DIR := build

# Debian packages the build, the tests and the benchmarks need.
DEPS := cmake ninja-build g++ liblapack-dev liblapacke-dev libcli11-dev libfmt-dev \
        nlohmann-json3-dev libgtest-dev libgmock-dev python3 python3-pytest \
        python3-dev pybind11-dev python3-numpy python3-scipy python3-matplotlib clang-format \
        python3-pip python3-setuptools python3-wheel mypy python3-nbconvert python3-ipykernel \
        pkg-config libfftw3-dev libtomlplusplus-dev libsqlite3-dev libssl-dev libopenmpi-dev openmpi-bin \
        slurmctld slurmd slurm-client munge
# The fuzzers: clang with libFuzzer and its sanitizer runtimes, and clang's OpenMP.
FUZZ_DEPS := clang-14 libclang-rt-14-dev libomp-14-dev
FUZZ_SECONDS ?= 300
# Sanitizer runs: a memory error, a leak or undefined behaviour ends the process with exit 86,
# which every test there counts as a failure.
SANITIZE_ENV := ASAN_OPTIONS=detect_leaks=1:exitcode=86 \
        UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86

.PHONY: all deps build test check test-long test-release test-slurm test-sanitize fuzz fuzz-smoke fuzz-build fuzz-deps run bench bench-large \
        clean format format-check

all: build

deps:
	@scripts/install-deps.sh $(DEPS)

$(BUILD_DIR)/build.ninja:
	cmake --preset $(PRESET)

build: deps $(BUILD_DIR)/build.ninja
	cmake --build --preset $(PRESET)

test: test-release

# (One ctest run over both sets, so that its jobs balance the long suites with the rest.)
check: build
	ctest --preset $(PRESET)
	$(MAKE) test-sanitize fuzz-smoke

test-release: build
	ctest --preset $(PRESET) -LE long

# The suites too long for a newcomer's check (reproduce's verdicts, the pip build of the Python
# package: ~6 and ~4 min on 2 cores).
test-long: build
	ctest --preset $(PRESET) -L long

# The real one-node Slurm test alone (it is part of test-release too).
test-slurm: build
	ctest --preset $(PRESET) -R '^slurm$$' --output-on-failure

# The sanitizer build runs every unit test but one: the instrumentation changes how the mode sums
# vectorise, so their last bits, and HardWall.AgreesWithExtendedPrecisionRun checks the release
# build's digits at a tolerance the instrumented build crosses (tests/test_hard_wall.cpp).
SANITIZE_SKIP := HardWall.AgreesWithExtendedPrecisionRun
test-sanitize: deps
	cmake --preset sanitize
	cmake --build --preset sanitize --target restitution restitution_tests
	$(SANITIZE_ENV) build-sanitize/tests/restitution_tests --gtest_brief=1 \
	  --gtest_filter=-$(SANITIZE_SKIP)
	$(SANITIZE_ENV) RESTITUTION_EXE=build-sanitize/restitution RESTITUTION_NO_MPI_TESTS=1 \
	  $(PYTHON) -m pytest -q -p no:cacheprovider tests/cli/test_bad_inputs.py \
	  tests/cli/test_safety.py tests/cli/test_checkpoint.py tests/cli/test_sweep.py \
	  tests/cli/test_files.py tests/cli/test_sweep_safety.py tests/cli/test_checkpoint_safety.py

fuzz-deps:
	@scripts/install-deps.sh $(FUZZ_DEPS)

build-fuzz/build.ninja: | fuzz-deps
	cmake --preset fuzz

fuzz-build: deps fuzz-deps build-fuzz/build.ninja
	cmake --build --preset fuzz --target fuzz_chain_file fuzz_options fuzz_checkpoint fuzz_spec

# Each harness reads its seed corpus and grows a scratch one; a finding is written to
# build-fuzz/findings/ (crash-*, timeout-*, oom-*, leak-*) and fails the target.
fuzz: fuzz-build
	scripts/fuzz.sh $(FUZZ_SECONDS)

fuzz-smoke: fuzz-build
	scripts/fuzz.sh 30

run: build
	$(BUILD_DIR)/restitution reproduce --out out --force

# The scipy peer needs numpy and scipy; LAMMPS (package lammps) is used when installed.
BENCH_DEPS := python3-numpy python3-scipy

bench: build
	@scripts/install-deps.sh $(BENCH_DEPS)
	$(PYTHON) bench/bench.py --exe $(BUILD_DIR)/restitution
	$(PYTHON) bench/csv_writer.py --exe $(BUILD_DIR)/restitution
	$(PYTHON) bench/sweep.py --exe $(BUILD_DIR)/restitution
	PYTHONPATH=$(BUILD_DIR)/python $(PYTHON) bench/python_views.py
	$(PYTHON) bench/convolution.py --exe $(BUILD_DIR)/restitution accuracy timing

bench-large: build
	$(PYTHON) bench/bench.py --exe $(BUILD_DIR)/restitution --sizes 1000000 --repeat 1 \
	  --peers-n 0 --spectrum-n 0 --md-sizes "" --load-sizes ""
	$(PYTHON) bench/convolution.py --exe $(BUILD_DIR)/restitution timing \
	  --sizes 10000,100000,1000000,10000000 --modes-max 100000
	$(PYTHON) bench/convolution.py --exe $(BUILD_DIR)/restitution asymptote --max-n 10000000
	cmake --build $(BUILD_DIR) --target far_field_probe
	$(BUILD_DIR)/far_field_probe 100000000 134218728

format: deps
	scripts/format.sh

format-check: deps
	scripts/format.sh --check

clean:
	rm -rf $(BUILD_DIR)
