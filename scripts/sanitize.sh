#!/usr/bin/env bash
# The default test suite under AddressSanitizer and UndefinedBehaviorSanitizer (issue 25):
# everything built with -fsanitize=address,undefined (SPH_SANITIZE) at -O1 with NDEBUG as in
# Release, then `ctest -LE long`, then the readers' fuzz test for FUZZ_INPUTS inputs per
# reader (default 20000; scripts/fuzz.sh runs more). A UBSan report is fatal
# (-fno-sanitize-recover), so the test that triggers one fails.
#   BUILD_DIR (build-sanitize)   build folder
# Expects the packages of scripts/install-deps.sh. About 20 min to build and 20 min to test
# on 2 cores.
#
# NDEBUG: without it CGAL's assertions fire on the flat cells that a lattice's Delaunay
# triangulation holds (four co-circular points of a square), whose circumradius Release
# computes as infinite and the alpha shape never takes.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-sanitize}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" -DSPH_SANITIZE=ON -DSPH_BUILD_BENCH=OFF \
  > /dev/null
ninja -C "$BUILD_DIR"
source scripts/sanitizer-options.sh
ctest --test-dir "$BUILD_DIR" -LE long --output-on-failure -j 2 --timeout 1800
BUILD_DIR=$BUILD_DIR INPUTS=${FUZZ_INPUTS:-20000} scripts/fuzz.sh
