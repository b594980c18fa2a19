#!/usr/bin/env bash
# The whole test suite: install missing Debian packages, configure (warnings are errors), build,
# run every test with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build-tests -DCMAKE_BUILD_TYPE=Release -DARTISAN_BUILD_TESTS=ON -DARTISAN_WERROR=ON
cmake --build build-tests -j2
cd build-tests && ctest -j2 --output-on-failure --timeout 600
