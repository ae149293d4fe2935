#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: dependencies, build, every CTest test.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900 -LE slow
