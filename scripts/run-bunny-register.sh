#!/usr/bin/env bash
# The bunny registration evaluation (not a test): the ten real Cyberware scans of
# ../shared/data/bunny registered by `artisan register` with no initial poses, each view's pose
# compared with bun.conf's relative to bun000 (scripts/bunny_eval.py poses). Installs missing
# Debian packages and builds the command in build-bench (ARTISAN_BENCH_BUILD names another build
# directory). Extra arguments go to `artisan register`. ARTISAN_BUNNY_DIR names the data folder.
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${ARTISAN_BUNNY_DIR:-../shared/data/bunny}
B=${ARTISAN_BENCH_BUILD:-build-bench}
SCANS="bun000 bun045 bun090 bun180 bun270 bun315 chin ear_back top2 top3"
for f in bun.conf bun_zipper.ply; do
  [ -f "$DATA/$f" ] || { echo "run-bunny-register: $DATA/$f is missing" >&2; exit 1; }
done
./scripts/install-deps.sh
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release > "$B-configure.log" 2>&1 ||
  { cat "$B-configure.log"; exit 1; }
rm -f "$B-configure.log"
cmake --build "$B" -j2 --target artisan_cli
OUT=out/bunny_register
mkdir -p "$OUT"
views=()
for s in $SCANS; do views+=("$DATA/$s.ply"); done
start=$(date +%s.%N)
"$B/tools/artisan" register "${views[@]}" --out "$OUT/poses.json" "$@" > "$OUT/register.txt"
end=$(date +%s.%N)
tail -1 "$OUT/register.txt"
echo
echo "## The ten Stanford bunny scans registered with no initial poses (wall time $(python3 -c "print(f'{$end-$start:.1f}')") s)"
echo
python3 scripts/bunny_eval.py poses "$DATA/bun.conf" "$DATA/bun_zipper.ply" "$OUT/poses.json"
