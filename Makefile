# The commands people type. Each one installs what it needs (Debian packages, only those missing), configures,
# builds and runs. Build folders: build/ (Release), build-debug/ (Debug + sanitizers).
SHELL := /bin/bash
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test bench demo debug-test clean help

all: build

help:
	@echo "make demo        set up and run the default simulation (Pat steps in place, takes a push, recovers)"
	@echo "make test        set up, build and run the whole test suite"
	@echo "make bench       build and run the benchmarks"
	@echo "make debug-test  the test suite under AddressSanitizer/UBSan in build-debug/"
	@echo "make clean       remove build folders"

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	@scripts/run-benchmarks.sh $(BUILD)

debug-test: deps
	@cmake -S . -B build-debug -DCMAKE_BUILD_TYPE=Debug -DRMPWBC_SANITIZE=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build build-debug -j $(JOBS)
	@cd build-debug && ctest --output-on-failure -j $(JOBS)

demo: build
	@scripts/demo.sh $(BUILD)

clean:
	rm -rf build build-debug
