#!/usr/bin/env bash
# The default test suite under AddressSanitizer and UndefinedBehaviorSanitizer (issue 25):
# every program and test built with -fsanitize=address,undefined at -O1 (a UBSan report is
# fatal, so the test that triggers it fails), then `ctest -LE long`. Then the readers' fuzz
# test for FUZZ_INPUTS mutated inputs (default 20000; scripts/fuzz.sh runs more).
#   BUILD_DIR (build-sanitize)   build folder
# Expects the packages of scripts/install-deps.sh. About 15 min to build on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-sanitize}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSPH_SANITIZE=ON -DSPH_BUILD_BENCH=OFF > /dev/null
ninja -C "$BUILD_DIR"
# detect_leaks=0: HDF5 and VTK keep allocations past exit by design; leaks are not the aim.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$BUILD_DIR" -LE long --output-on-failure -j 2 --timeout 1800
SPH_FUZZ_INPUTS=${FUZZ_INPUTS:-20000} "$BUILD_DIR/tests/test_unit_fuzz_readers"
