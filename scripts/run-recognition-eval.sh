#!/usr/bin/env bash
# The recognition evaluation (benchmarks/recognition_eval.cpp; a benchmark, not a test): install
# missing Debian packages, configure build-bench with the benchmarks on, build recognition_eval,
# run it with its default fixed seed. The markdown table goes to stdout, per-scene progress to
# stderr, and every scene, object and detection to out/recognition_eval.json. Extra arguments
# go to the program (e.g. --scenes 5 --verbose; see --help). ARTISAN_BENCH_BUILD names another
# build directory.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${ARTISAN_BENCH_BUILD:-build-bench}
./scripts/install-deps.sh
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release -DARTISAN_BUILD_BENCHMARKS=ON \
  -DARTISAN_BUILD_TESTS=OFF > "$B-configure.log" 2>&1 || { cat "$B-configure.log"; exit 1; }
rm -f "$B-configure.log"
cmake --build "$B" -j2 --target recognition_eval
mkdir -p out
"$B"/benchmarks/recognition_eval --json out/recognition_eval.json "$@"
