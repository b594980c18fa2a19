#!/usr/bin/env bash
# The bunny capture evaluation (not a test): the ten real Cyberware scans of ../shared/data/bunny
# registered by `artisan register` with no initial poses and merged by `artisan merge`; each
# view's pose compared with bun.conf's relative to bun000 (scripts/bunny_eval.py poses) and the
# merged mesh with bun_zipper.ply (`artisan compare`). In the same run, Open3D 0.16 (Debian's
# python3-open3d, installed here) does the same task by its documented recipe
# (benchmarks/peers/open3d_register_merge.py), measured the same way. Builds in build-bench
# (ARTISAN_BENCH_BUILD names another directory); ARTISAN_BUNNY_DIR names the data folder; extra
# arguments go to `artisan register`.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/bench-build.sh
DATA=${ARTISAN_BUNNY_DIR:-../shared/data/bunny}
SCANS="bun000 bun045 bun090 bun180 bun270 bun315 chin ear_back top2 top3"
for f in bun.conf bun_zipper.ply; do
  [ -f "$DATA/$f" ] || { echo "run-bunny-register: $DATA/$f is missing" >&2; exit 1; }
done
bench_build --peers artisan_cli
ARTISAN="$B/tools/artisan"
OUT=out/bunny_register
mkdir -p "$OUT"
views=()
for s in $SCANS; do views+=("$DATA/$s.ply"); done
now() { date +%s.%N; }
secs() { python3 -c "print(f'{$2-$1:.1f}')"; }

t0=$(now)
"$ARTISAN" register "${views[@]}" --out "$OUT/poses.json" "$@" > "$OUT/register.txt"
t1=$(now)
"$ARTISAN" merge "${views[@]}" --poses "$OUT/poses.json" --out "$OUT/merged.ply" -q > "$OUT/merge.txt"
t2=$(now)
python3 scripts/bunny_eval.py frame-pose "$DATA/bun.conf" bun000.ply "$OUT/bun000_to_world.json"
"$ARTISAN" compare "$OUT/merged.ply" "$DATA/bun_zipper.ply" --pose "$OUT/bun000_to_world.json" \
  > "$OUT/compare.txt"

echo "## Artisan: register $(secs "$t0" "$t1") s + merge $(secs "$t1" "$t2") s (wall time)"
echo
python3 scripts/bunny_eval.py poses "$DATA/bun.conf" "$DATA/bun_zipper.ply" "$OUT/poses.json"
echo
cat "$OUT/merge.txt" "$OUT/compare.txt"

echo
echo "## Open3D $(/usr/bin/python3 -c 'import open3d; print(open3d.__version__)'): FPFH + RANSAC + ICP, pose graph, Poisson"
echo
/usr/bin/python3 benchmarks/peers/open3d_register_merge.py --out-poses "$OUT/open3d_poses.json" \
  --out-mesh "$OUT/open3d_mesh.ply" "${views[@]}" > "$OUT/open3d.json"
python3 -c "import json; j = json.load(open('$OUT/open3d.json')); print(f\"register {j['register_s']:.1f} s + merge {j['merge_s']:.1f} s\")"
echo
python3 scripts/bunny_eval.py poses "$DATA/bun.conf" "$DATA/bun_zipper.ply" "$OUT/open3d_poses.json"
echo
"$ARTISAN" compare "$OUT/open3d_mesh.ply" "$DATA/bun_zipper.ply" --pose "$OUT/bun000_to_world.json"
echo
echo "## Open3D's Poisson merge at Artisan's poses (the merges alone compared)"
echo
/usr/bin/python3 benchmarks/peers/open3d_register_merge.py --poses "$OUT/poses.json" \
  --out-poses "$OUT/open3d_given.json" --out-mesh "$OUT/open3d_on_artisan.ply" "${views[@]}" \
  > "$OUT/open3d_on_artisan.json"
python3 -c "import json; j = json.load(open('$OUT/open3d_on_artisan.json')); print(f\"merge {j['merge_s']:.1f} s\")"
"$ARTISAN" compare "$OUT/open3d_on_artisan.ply" "$DATA/bun_zipper.ply" --pose "$OUT/bun000_to_world.json"
