#!/usr/bin/env bash
# The library scaling benchmark (not a test): generated libraries of 10, 100 and 1,000 models
# (the samples and parametric variants, benchmarks/library_variants.cpp), each built by
# parallel `artisan import` processes writing one database, indexed, scanned and recognized
# with the library index, by brute force over the same stacks, and with only each scene's true
# models selected (scripts/library_scaling.py). Scenes are the held-out seeds 1000-1029.
#   run-library-scaling.sh [--sizes 10,100,1000] [--scenes N] [--first SEED] [--brute-scenes N]
# Builds in build-bench (ARTISAN_BENCH_BUILD); writes out/library_scaling/ (about 5 GB for
# 1,000 models).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/bench-build.sh
bench_build artisan_cli library_variants
python3 scripts/library_scaling.py --artisan "$B/tools/artisan" \
  --variants-tool "$B/benchmarks/library_variants" --out out/library_scaling "$@" \
  | tee out/library_scaling.md
