#!/usr/bin/env bash
# The test command of README.md (and of CI): install the Debian packages, build, run the
# default test suite (every label but `long`). Pass `--long` to run the long validation runs.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
if [ "${1:-}" = "--long" ]; then
  ctest --test-dir "$BUILD_DIR" -L long --output-on-failure
else
  ctest --test-dir "$BUILD_DIR" -LE long --output-on-failure -j 2 --timeout 900
fi
