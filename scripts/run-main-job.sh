#!/usr/bin/env bash
# The main job: install missing Debian packages, configure, build, build a model library from
# samples/models/ and print what is in it, index it, scan a sample scene with the simulated laser
# rangefinder and process the scan into a clean scene mesh, recognize, record the run in the operator's
# workspace and export the world model. Output goes to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DARTISAN_BUILD_TESTS=OFF > build-configure.log 2>&1 \
  || { cat build-configure.log; exit 1; }
rm -f build-configure.log
cmake --build build -j2 --target artisan_cli
A=build/tools/artisan
M=samples/models
mkdir -p out
DB=out/samples.db
rm -f "$DB" "$DB-wal" "$DB-shm"
echo "== building the model library $DB from $M (units per samples/models/README.md)"
$A import $M/valve.stl $M/elbow.obj $M/vessel.3ds --unit mm --db "$DB"
$A import $M/tee.off --unit cm --db "$DB"
$A import $M/flange.ply --unit in --db "$DB"
$A import $M/pump.dae $M/fan.glb --db "$DB"   # Collada and glTF declare their own units
echo "== the library"
$A db list --db "$DB"
echo "== one model in full"
$A db show valve --db "$DB"
echo "== spin images of three oriented points of the valve (picture: out/valve_spin.png)"
$A spin valve --db "$DB" --point 0 --point 500 --point 1500 --png out/valve_spin.png
$A db check --db "$DB"
echo "== the library index: every model's spin images at one shared bin size, compressed by principal"
echo "   components, a kd-tree forest over them, near-symmetries found once"
$A index build --db "$DB"
echo "== scanning samples/scenes/valve_and_pump.json (simulated Perceptron: 256x256, 10 frames, seed 1)"
$A scan samples/scenes/valve_and_pump.json --db "$DB" --out out/valve_and_pump --frames 10 --seed 1
echo "== processing the scan (grid mesh, incidence, small patches, Taubin; preview: out/valve_and_pump/preview.png)"
$A process out/valve_and_pump/scan.arimg --roi 16,16,240,240 --png out/valve_and_pump/preview.png \
   --out out/valve_and_pump/scene_mesh.ply
echo "== recognizing every model of the library in the scan through the index (checked against"
echo "   truth.json; picture: out/recognize.png, models found: out/found.ply, report: out/recognize.json)"
WS=out/site.workspace
rm -f "$WS" "$WS-wal" "$WS-shm"
$A recognize --db "$DB" --scene out/valve_and_pump/scan.arimg --roi 16,16,240,240 \
   --all --truth out/valve_and_pump/truth.json --workspace "$WS" \
   --json out/recognize.json --png out/recognize.png --mesh-out out/found.ply
echo "== the operator's workspace $WS: the run recorded; every detection accepted here (an operator"
echo "   decides in \`artisan serve\`), then the world model for planners (glTF 2: out/world.gltf)"
for id in $($A world list --workspace "$WS" --json | python3 -c 'import json, sys; print(" ".join(str(d["id"]) for d in json.load(sys.stdin)))'); do
  $A world decide --workspace "$WS" --detection "$id" accepted
done
$A world export --workspace "$WS" --out out/world.gltf
echo "== to decide in a browser: $A serve --db $DB --workspace $WS  (http://127.0.0.1:8080/)"
