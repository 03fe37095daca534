#!/usr/bin/env bash
# The readers' fuzz test (tests/unit/fuzz_readers.cpp) for many more inputs than the suite
# runs: mutated snapshots through the snapshot reader, mutated scenes through the scene
# parser and the materials, each accepted or refused with an InputError; no crash, hang or
# sanitizer report. Uses the sanitizer build of scripts/sanitize.sh when there is one.
#   INPUTS (200000)   inputs per reader
#   BATCH (1000)      inputs per process: HDF5 1.10 does not recover all its state from
#                     damaged files read one after another in one process (a program reads
#                     one); a batch may still end in HDF5's stack smash (seen in 1 of 30),
#                     which the failing input alone does not reproduce
#   BUILD_DIR         build folder (default: build-sanitize if built, else build)
# A failure names its input; SPH_FUZZ_DUMP=K writes input K to fuzz_input.h5/.toml.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${BUILD_DIR:-}" ]; then
  BUILD_DIR=build
  [ -x build-sanitize/tests/test_unit_fuzz_readers ] && BUILD_DIR=build-sanitize
fi
source scripts/sanitizer-options.sh
INPUTS=${INPUTS:-200000} BATCH=${BATCH:-1000}
for ((first = 0; first < INPUTS; first += BATCH)); do
  last=$((first + BATCH < INPUTS ? first + BATCH : INPUTS))
  echo "fuzz: inputs $first to $((last - 1))"
  SPH_FUZZ_FIRST=$first SPH_FUZZ_INPUTS=$last timeout 3600 \
    "$BUILD_DIR/tests/test_unit_fuzz_readers" --gtest_brief=1
done
