# The commands people type. Each one installs what it needs (Debian packages, only those missing), configures,
# builds and runs. Build folders: build/ (Release, portable x86-64), build-bench/ (Release for the robot computer's
# instruction set), build-debug/ (Debug + sanitizers).
SHELL := /bin/bash
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# ccache (installed by scripts/install-deps.sh) makes rebuilds and parallel work trees cheap; CCACHE_BASEDIR turns
# absolute paths into relative ones so that two clones of the tree share cache entries.
LAUNCHER := $(if $(shell command -v ccache),-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
export CCACHE_BASEDIR ?= $(abspath $(CURDIR)/..)
# Benchmarks time the firmware as it is deployed: built for the robot computer's instruction set (x86-64-v3) when
# this machine can run it (scripts/robot-isa.sh). `make bench BENCH_MARCH=` benchmarks the portable build.
BENCH_BUILD ?= build-bench
BENCH_MARCH ?= $(shell scripts/robot-isa.sh)

# make fuzz: seconds per libFuzzer target (scripts/fuzz.sh); the issue's acceptance run is FUZZ_SECONDS=600.
FUZZ_SECONDS ?= 60
# Sanitizer builds at -O1 (a fraction of -O0's run time, still precise reports).
SANITIZER_FLAGS := -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g -fno-omit-frame-pointer"
# ThreadSanitizer runs over the tests that start threads (sweep workers, parallel ODE worlds).
TSAN_TESTS ?= test_push_sweep test_sim_world
TSAN_PATTERN ?= PushSweep|Thread|Parallel

.PHONY: all deps configure build test bench demo debug-test tsan-test fuzz clean help

all: build

help:
	@echo "make demo        set up and run the default simulation (Pat steps in place, takes a push, recovers)"
	@echo "make test        set up, build and run the whole test suite"
	@echo "make bench       build (for the robot computer's instruction set) and run the benchmarks"
	@echo "make debug-test  the test suite under AddressSanitizer/UBSan in build-debug/ (-O1)"
	@echo "make tsan-test   the threaded tests under ThreadSanitizer in build-tsan/"
	@echo "make fuzz        each libFuzzer target for FUZZ_SECONDS (default 60) s; corpora in test/fuzz/corpus/"
	@echo "make clean       remove build folders"

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(LAUNCHER) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@scripts/test-robot-isa.sh $(BENCH_BUILD) "$(BENCH_MARCH)" $(JOBS)

bench: deps
	@echo "benchmarks: build $(BENCH_BUILD)/, -march=$(if $(BENCH_MARCH),$(BENCH_MARCH),x86-64 (portable))"
	@cmake -S . -B $(BENCH_BUILD) -DCMAKE_BUILD_TYPE=Release -DRMPWBC_MARCH=$(BENCH_MARCH) $(LAUNCHER) $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BENCH_BUILD) -j $(JOBS) --target $$(cat $(BENCH_BUILD)/benchmarks.txt)
	@scripts/run-benchmarks.sh $(BENCH_BUILD)

debug-test: deps
	@cmake -S . -B build-debug -DCMAKE_BUILD_TYPE=Debug -DRMPWBC_SANITIZE=ON $(SANITIZER_FLAGS) $(LAUNCHER) $(CMAKE_FLAGS) >/dev/null
	@cmake --build build-debug -j $(JOBS)
	@cd build-debug && ctest --output-on-failure -j $(JOBS)

tsan-test: deps
	@cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Debug -DRMPWBC_SANITIZE_THREAD=ON -DRMPWBC_BUILD_BENCHMARKS=OFF $(SANITIZER_FLAGS) $(LAUNCHER) $(CMAKE_FLAGS) >/dev/null
	@cmake --build build-tsan -j $(JOBS) --target $(TSAN_TESTS)
	@cd build-tsan && TSAN_OPTIONS="halt_on_error=1" ctest --output-on-failure -j $(JOBS) -R "$(TSAN_PATTERN)"

fuzz: build
	@scripts/fuzz.sh $(FUZZ_SECONDS)

demo: build
	@scripts/demo.sh $(BUILD)

clean:
	rm -rf build build-bench build-debug build-tsan build-fuzz
