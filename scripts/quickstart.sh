#!/usr/bin/env bash
# The first command of README.md: install the Debian packages, build, run the main sample.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
exec ./samples/main.sh
