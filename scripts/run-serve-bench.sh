#!/usr/bin/env bash
# The artisan serve benchmarks (build-tests must be built with the tests, which install the npm
# packages): the page's load time to a stored 256 x 256 scan and its detections (20 new tabs of
# headless chromium), then 50 concurrent API clients for 60 s (no failed request, no lost
# decision). Results in out/serve_bench/.
set -euo pipefail
cd "$(dirname "$0")/.."
B=build-tests
OUT=out/serve_bench
mkdir -p "$OUT"
export ARTISAN_BIN=$PWD/$B/tools/artisan ARTISAN_SAMPLES=$PWD/samples ARTISAN_TEST_TMP=$PWD/$OUT/tmp
export CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
node $B/tests/web/page_load.mjs 20 --json "$OUT/page_load.json"
node $B/tests/web/load.mjs 60 50 --json "$OUT/api_load.json"
