#!/usr/bin/env bash
# The bunny evaluation (not a test): real Cyberware range scans of the Stanford
# bunny, recognized with the `artisan` command. Installs missing Debian
# packages, builds the command in build-bench (ARTISAN_BENCH_BUILD names
# another build directory), imports bun_zipper.ply into a fresh model database
# under out/bunny_eval/, recognizes the bunny in each of the ten scans and
# prints markdown tables of each detection's error against the bun.conf pose
# (scripts/bunny_eval.py says how it is measured). Extra arguments go to every
# `artisan recognize` (e.g. --subsample 1). Each scan is read directly
# (`--scene bun000.ply`: a Stanford range grid, poses in the scan file's own
# frame, the scanner 1 m above its points; docs/modules/sensor.md).
# ARTISAN_BUNNY_DIR names the data folder (default ../shared/data/bunny).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/bench-build.sh
DATA=${ARTISAN_BUNNY_DIR:-../shared/data/bunny}
SCANS="bun000 bun045 bun090 bun180 bun270 bun315 chin ear_back top2 top3"
for f in bun.conf bun_zipper.ply; do
  [ -f "$DATA/$f" ] || { echo "run-bunny-eval: $DATA/$f is missing" >&2; exit 1; }
done
bench_build artisan_cli
ARTISAN="$B/tools/artisan"
OUT=out/bunny_eval
rm -rf "$OUT"
mkdir -p "$OUT"
"$ARTISAN" import "$DATA/bun_zipper.ply" --name bunny --db "$OUT/bunny.db" -q

# recognize NAME SCENE-FILE: the JSON and text reports in $OUT/NAME.{json,txt}.
recognize() {
  echo "recognizing the bunny in $2" >&2
  "$ARTISAN" recognize --db "$OUT/bunny.db" --scene "$2" --all --hypotheses \
    --json "$OUT/$1.json" "${@:3}" > "$OUT/$1.txt" 2> "$OUT/$1.log"
}

rows=()
for s in $SCANS; do
  recognize "$s" "$DATA/$s.ply" "$@"
  rows+=("$s.ply,$OUT/$s.json,$OUT/$s.txt")
done
echo
echo "## The ten Stanford bunny scans read directly${*:+ ($*)}"
echo
python3 scripts/bunny_eval.py table "$DATA/bun.conf" "$DATA/bun_zipper.ply" "${rows[@]}"
