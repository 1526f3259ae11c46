# The commands people type. Each one installs what it needs (Debian packages, only those missing), configures,
# builds and runs. Build folders: build/ (Release, portable x86-64), build-bench/ (Release for the robot computer's
# instruction set), build-debug/ (Debug + sanitizers).
SHELL := /bin/bash
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# ccache (installed by scripts/install-deps.sh) makes rebuilds and parallel work trees cheap; CCACHE_BASEDIR turns
# absolute paths into relative ones so that two clones of the tree share cache entries.
# Decided in each recipe's shell, after `deps` has installed ccache: decided when make parses this file, the first
# configure on a fresh machine had no launcher and the next one changed every compile rule (a full rebuild).
LAUNCHER = $$(command -v ccache >/dev/null && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
export CCACHE_BASEDIR ?= $(abspath $(CURDIR)/..)
# Benchmarks time the firmware as it is deployed: built for the robot computer's instruction set (x86-64-v3) when
# this machine can run it (scripts/robot-isa.sh). `make bench BENCH_MARCH=` benchmarks the portable build.
BENCH_BUILD ?= build-bench
BENCH_MARCH ?= $(shell scripts/robot-isa.sh)
# The robot's package: built for the robot computer's instruction set whatever this machine runs (it is not run
# here, only packed; the package tests run it only when this CPU can).
PACKAGE_BUILD ?= build-package
PACKAGE_MARCH ?= x86-64-v3

# make fuzz: seconds per libFuzzer target (scripts/fuzz.sh); the issue's acceptance run is FUZZ_SECONDS=600.
FUZZ_SECONDS ?= 60
# Sanitizer builds at -O1 (a fraction of -O0's run time, still precise reports). The ASan + UBSan build uses clang:
# it compiles this Eigen-heavy code 1.8-2.8 times as fast as GCC 12 with the same flags (the heaviest units:
# test_qp_random.cpp 111 s -> 60 s, test_model_mass_matrix.cpp 59 s -> 21 s), and it is a second compiler over
# the whole code. The Release build, the package and ThreadSanitizer stay on GCC.
SANITIZER_FLAGS := -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1 -fno-omit-frame-pointer"
SANITIZER_CXX ?= clang++-14
# ThreadSanitizer runs over the tests that start threads: sweep and tuning workers of Pat and Mini Cheetah (of Pat's, one
# TinyPushSweep test: the others share its fixture's threaded run, which each test process would repeat), parallel
# ODE worlds, and pat-firmware's threads: the MPC thread with its lock-free rings in the closed loop
# (test_mpc_worker), the SPSC ring and the lockstep transport across threads (test_process_transports), the
# non-real-time thread taking records and answering the operator (test_nonrealtime_service).
TSAN_TESTS ?= test_push_sweep test_mc_collision_scenario test_mc_collision_tuning test_sim_world test_sim_stand \
              test_mpc_worker test_teleop test_process_transports test_nonrealtime_service
TSAN_PATTERN ?= Thread|Parallel|MpcWorker|SpscRing|LockstepTransport|LatestValueMailbox|NonRealtimeService

.PHONY: all deps configure build test bench demo debug-test tsan-test fuzz clean help collision-sweep collision-tune sweep hil walk-check \
        bench-firmware soak kernel-test package package-test deploy

all: build

help:
	@echo "make demo        set up and run the default simulation (Pat steps in place, takes a push, recovers)"
	@echo "make test        set up, build and run the whole test suite"
	@echo "make bench       build (for the robot computer's instruction set) and run the benchmarks"
	@echo "make collision-sweep  Mini Cheetah's high-speed self-collision sweep (paper Fig. 5/6) into out/collision-sweep/"
	@echo "make collision-tune   the tuned APF / CBF / RMP comparison (training + held-out seeds) and the scaling figure into out/collision-tune/"
	@echo "make sweep       the paper's push-recovery experiment at its size (10,000 trials) into out/sweep-paper/"
	@echo "make walk-check  issue 26's walking table (60 s per motion, seeds 1-5 and held-out 201-205) into out/walk-check/"
	@echo "make hil         pat-firmware against the simulator (two processes, lockstep; HIL_ARGS= for pat-sim hil)"
	@echo "make soak        one hour of pat-firmware against pat-sim hil with its log and a live client (SOAK_SECONDS=120 for a try)"
	@echo "make bench-firmware  pat-firmware's real-time loop for 60 s beside cyclictest (MPC thread vs inline)"
	@echo "make kernel-test boot the PREEMPT_RT kernel under QEMU and run the SocketCAN and firmware checks on vcan"
	@echo "make package     the robot computer's .deb (x86-64-v3) in $(PACKAGE_BUILD)/package/"
	@echo "make package-test check the package: contents, systemd units, lintian, install in a Debian 12 root"
	@echo "make deploy ROBOT=user@host  copy, install and restart on the robot (DRY_RUN=1 prints the steps)"
	@echo "make debug-test  the whole test suite under AddressSanitizer + UBSan in build-debug/ (-O1; CI runs it)"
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

# The whole suite under ASan + UBSan, in CI (docs/testing.md, "Sanitizers"). The allocation
# tests skip themselves (ASan's allocator cannot be interposed); the instruction budget is a Release-only test.
debug-test: deps
	@scripts/install-deps.sh clang
	@cmake -S . -B build-debug -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=$(SANITIZER_CXX) -DRMPWBC_SANITIZE=ON -DRMPWBC_BUILD_BENCHMARKS=OFF $(SANITIZER_FLAGS) $(LAUNCHER) $(CMAKE_FLAGS) >/dev/null
	@cmake --build build-debug -j $(JOBS)
	@cd build-debug && ctest --output-on-failure -j $(JOBS)

# The paper's push experiment at its size: 10 forces x 25 directions x 4 instants x 2 strategies x 5 seeds =
# 10,000 trials, branched from saved lead-ins; a killed run continues where it stopped (same command).
SWEEP_GRID ?= --forces 10:100:10 --directions 0:345.6:14.4 --seeds 5
SWEEP_OUT ?= out/sweep-paper
sweep: configure
	@cmake --build $(BUILD) -j $(JOBS) --target pat-sim
	@$(BUILD)/sim_host/pat-sim sweep $(SWEEP_GRID) --out $(SWEEP_OUT)
# Issue 26's walking table on the shipped pat.cfg (scripts/walk-tracking.sh; docs/results/walking/README.md): the
# training seeds, then the held-out ones. Exit status: the criteria met on both.
walk-check: configure
	@cmake --build $(BUILD) -j $(JOBS) --target pat-sim
	@scripts/walk-tracking.sh --pat-sim $(BUILD)/sim_host/pat-sim --seeds "1 2 3 4 5" --out out/walk-check/training; a=$$?; \
	 scripts/walk-tracking.sh --pat-sim $(BUILD)/sim_host/pat-sim --seeds "201 202 203 204 205" --out out/walk-check/heldout; \
	 b=$$?; exit $$(( a || b ))
# The kernel test bench: Debian's PREEMPT_RT kernel under QEMU with vcan (scripts/kernel-test/run.sh). Builds only
# the programs it puts into the guest (those that exist: build/kernel-test-targets.txt).
kernel-test: configure
	@scripts/install-deps.sh kernel
	@cmake --build $(BUILD) -j $(JOBS) --target $$(cat $(BUILD)/kernel-test-targets.txt)
	@scripts/kernel-test/run.sh $(BUILD)

package: deps
	@scripts/install-deps.sh package
	@cmake -S . -B $(PACKAGE_BUILD) -DCMAKE_BUILD_TYPE=Release -DRMPWBC_MARCH=$(PACKAGE_MARCH) -DRMPWBC_BUILD_TESTS=OFF \
	  -DRMPWBC_BUILD_BENCHMARKS=OFF -DCMAKE_SKIP_INSTALL_ALL_DEPENDENCY=ON $(LAUNCHER) $(CMAKE_FLAGS) >/dev/null
	@JOBS=$(JOBS) scripts/package/build-package.sh $(PACKAGE_BUILD)

package-test: deps
	@scripts/install-deps.sh package
	@scripts/package/test-package.sh $(PACKAGE_BUILD) $(PACKAGE_MARCH)

# DRY_RUN=1 prints the steps without building or connecting.
deploy: $(if $(filter 1,$(DRY_RUN)),,package)
	@scripts/package/deploy.sh $(PACKAGE_BUILD) "$(ROBOT)"
tsan-test: deps
	@cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Debug -DRMPWBC_SANITIZE_THREAD=ON -DRMPWBC_BUILD_BENCHMARKS=OFF $(SANITIZER_FLAGS) $(LAUNCHER) $(CMAKE_FLAGS) >/dev/null
	@cmake --build build-tsan -j $(JOBS) --target $(TSAN_TESTS)
	@cd build-tsan && TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/test/sanitizers/tsan.supp" \
	  ctest --output-on-failure -j $(JOBS) -R "$(TSAN_PATTERN)"

fuzz: build
	@scripts/install-deps.sh clang
	@scripts/fuzz.sh $(FUZZ_SECONDS)

demo: build
	@scripts/demo.sh $(BUILD)

# The paper's Mini Cheetah experiment (none, APF, CBF, RMP over alpha; about 2 minutes on 2 cores). Not in `make test`.
hil: configure
	@cmake --build $(BUILD) -j $(JOBS) --target pat-firmware pat-ctl pat-sim
	@scripts/run-hil.sh $(BUILD) $(HIL_ARGS)

# The one-hour soak (issue 27; not in make test): SOAK_SECONDS=120 make soak for a two-minute try. Figures of the
# hour: docs/results/soak-1h/README.md.
SOAK_OUT ?= out/soak
soak: configure
	@cmake --build $(BUILD) -j $(JOBS) --target pat-firmware pat-sim pat-ctl pat-log replay_page
	@scripts/soak.sh $(BUILD) $(SOAK_OUT)

bench-firmware: configure
	@cmake --build $(BUILD) -j $(JOBS) --target pat-firmware pat-sim
	@scripts/bench-firmware-rt.sh $(BUILD) $(or $(BENCH_SECONDS),60)

collision-sweep: configure
	@cmake --build $(BUILD) -j $(JOBS) --target mc-sim
	@$(BUILD)/sim_host/mc-sim collision-sweep --out out/collision-sweep

# The tuned comparison (docs/experiments/self-collision.md): the search on the training seeds, every
# method's choice on the held-out seeds, the ablations, then the scaling replay (wall clock, and instructions per
# tick under callgrind). TUNE_ARGS= passes options to mc-sim collision-tune (e.g. --samples 32 for a quick run).
TUNE_OUT ?= out/collision-tune
collision-tune: configure
	@cmake --build $(BUILD) -j $(JOBS) --target mc-sim collision_scaling_profile
	@$(BUILD)/sim_host/mc-sim collision-tune --threads $(JOBS) --out $(TUNE_OUT) $(TUNE_ARGS)
	@scripts/collision-scaling-instructions.sh $(BUILD)/test/collision/collision_scaling_profile $(TUNE_OUT)
	@$(BUILD)/sim_host/mc-sim collision-scaling --instructions $(TUNE_OUT)/scaling_instructions.csv --out $(TUNE_OUT)

clean:
	rm -rf build build-bench build-debug build-package build-tsan build-fuzz
