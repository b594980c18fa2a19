#!/usr/bin/env bash
# Regenerate every exported sample mesh in samples/models/ from src/*.scad.
#
#   samples/models/make_samples.sh        (from anywhere)
#
# Needs: openscad (2021.01), assimp command-line tool (5.2), python3 (stdlib).
# The output is deterministic: running the script twice gives byte-identical
# files.  Two things needed care:
#   * OpenSCAD 2021.01 triangulates the planar facets of a CSG result in an
#     order that depends on heap addresses, so the same .scad gives different
#     (equally valid) triangulations from run to run and from directory to
#     directory.  The script therefore runs openscad with address-space
#     randomisation switched off (setarch -R), with a minimal environment and
#     from a fixed build directory, /tmp/artisan-samples-build.  If setarch is
#     not available the files are still correct, only the triangulation may
#     differ from the committed one (the script warns).
#   * assimp writes the current time into Collada files; it is replaced by a
#     fixed date.
#
# Pipeline per model
#   1. openscad renders src/<name>.scad to an OFF file in millimetres
#      (a temporary build directory), meshtool.py checks that it is a closed,
#      consistently oriented manifold of the expected size.
#   2. The OFF is scaled to the unit the sample file is meant to be in
#      (meshtool.py scale) and converted with `assimp export`, then
#      post-processed where assimp's output needs it (see README.md).
#   3. meshtool.py manifest re-reads the raw coordinates of every exported
#      file, checks them against the millimetre mesh and the stated unit,
#      loads each file with `assimp info` and writes models.json.
set -euo pipefail
export LC_ALL=C

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$HERE"

# fixed path on purpose (see above); one run at a time
BUILD=/tmp/artisan-samples-build
exec 9> /tmp/artisan-samples-build.lock
if command -v flock > /dev/null; then flock 9; fi
rm -rf "$BUILD"
mkdir -p "$BUILD"
trap 'rm -rf "$BUILD"' EXIT

MODELS="flange elbow valve tee pump fan vessel"
FIXED_DATE="2000-01-01T00:00:00"

# run a command quietly; show its output only if it fails
quiet() {
    if ! "$@" > "$BUILD/log" 2>&1; then
        cat "$BUILD/log" >&2
        echo "FAILED: $*" >&2
        return 1
    fi
}

# assimp export that fails loudly (assimp sometimes exits 0 without writing)
aexport() {
    local in="$1" out="$2" fmt="$3"
    rm -f "$out"
    quiet assimp export "$in" "$out" "-f$fmt"
    [ -s "$out" ] || { echo "assimp wrote no $out" >&2; return 1; }
}

OPENSCAD="$(command -v openscad)"
NOASLR=()
if setarch "$(uname -m)" -R true 2> /dev/null; then
    NOASLR=(setarch "$(uname -m)" -R)
else
    echo "WARNING: setarch -R not usable; OpenSCAD's triangulation may differ" >&2
fi
# render BUILD/<name>.scad with a fixed environment, cwd and arguments
scad() {   # scad <name> <output file name> [openscad options...]
    local name="$1" out="$2"; shift 2
    ( cd "$BUILD" && quiet env -i PATH=/usr/bin:/bin HOME="$BUILD" LC_ALL=C \
        "${NOASLR[@]}" "$OPENSCAD" "$@" -o "$out" "$name.scad" )
}

echo "== 1. render and check (millimetres)"
for m in $MODELS; do
    cp "src/$m.scad" "$BUILD/$m.scad"
    scad "$m" "$m.off"
    python3 meshtool.py check "$BUILD/$m.off" --min-size 100 --max-size 900
done

echo "== 2. export"
# valve: binary STL in mm, written by OpenSCAD itself (correct facet normals)
scad valve valve.stl --export-format binstl
mv "$BUILD/valve.stl" valve.stl

# elbow: Wavefront OBJ in mm (no .mtl). assimp's OBJ exporter invents
# normals for meshes without normals (wrong ones), so they are stripped.
aexport "$BUILD/elbow.off" "$BUILD/elbow_raw.obj" objnomtl
python3 meshtool.py strip-obj-normals "$BUILD/elbow_raw.obj" elbow.obj elbow

# tee: OFF in centimetres
python3 meshtool.py scale "$BUILD/tee.off" tee.off 0.1

# flange: ASCII PLY in inches
python3 meshtool.py scale "$BUILD/flange.off" "$BUILD/flange_in.off" 1/25.4
aexport "$BUILD/flange_in.off" flange.ply ply

# fan: binary glTF 2 (.glb) in metres (glTF's own unit)
python3 meshtool.py scale "$BUILD/fan.off" "$BUILD/fan_m.off" 0.001
aexport "$BUILD/fan_m.off" fan.glb glb2
python3 meshtool.py fix-glb fan.glb fan

# pump: Collada with <unit name="millimeter" meter="0.001"/>, coordinates in mm
aexport "$BUILD/pump.off" "$BUILD/pump_raw.dae" collada
sed -e 's|<unit name="meter" meter="1" />|<unit name="millimeter" meter="0.001" />|' \
    -e "s|<created>[^<]*</created>|<created>$FIXED_DATE</created>|" \
    -e "s|<modified>[^<]*</modified>|<modified>$FIXED_DATE</modified>|" \
    -e 's|_yOFFRoot_|pump|g' -e 's|&lt;OFFRoot&gt;|pump|g' \
    "$BUILD/pump_raw.dae" > pump.dae
grep -q '<unit name="millimeter" meter="0.001" />' pump.dae \
    || { echo "pump.dae: unit tag not rewritten" >&2; exit 1; }

# vessel: 3D Studio (.3ds) in mm (the format has no unit field that assimp uses)
aexport "$BUILD/vessel.off" vessel.3ds 3ds

echo "== 3. verify exported files and write models.json"
row() { printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$@"; }
{
row flange flange.ply "PLY (ASCII)" in 25.4 false \
    "Weld-neck flange, 250 mm OD, raised face, 8 bolt holes, tapered hub and bevelled weld neck for a 5 in pipe."
row elbow elbow.obj "Wavefront OBJ" mm 1 false \
    "90-degree long-radius (1.5D) elbow, 4 in pipe, hollow, with a flange (8 bolt holes) on each leg."
row valve valve.stl "STL (binary)" mm 1 false \
    "Flanged gate valve, 400 mm face to face: ellipsoidal body, two drilled end flanges, bonnet with bolt heads, yoke, stem and four-spoke handwheel."
row tee tee.off "OFF" cm 10 false \
    "Reducing butt-weld tee (8 in run, 6 in branch), hollow, with girth-weld beads, chamfered ends and a crotch collar."
row pump pump.dae "Collada (.dae)" mm 1 true \
    "End-suction centrifugal pump casing: spiral volute, axial suction and tangential discharge nozzles with drilled flanges, bearing bracket, shaft end and three feet."
row fan fan.glb "glTF 2.0 binary (.glb)" m 1000 true \
    "Axial duct fan, 880 mm over the flanges: five twisted, tapered blades, hub with nose cone, motor with four struts, shroud with two drilled flanges."
row vessel vessel.3ds "3D Studio (.3ds)" mm 1 false \
    "Vertical pressure vessel on four legs: shell with 2:1 ellipsoidal heads, top and side flanged nozzles, inspection hatch, bottom drain, two lifting lugs."
} > "$BUILD/models.tsv"
python3 meshtool.py manifest "$BUILD/models.tsv" "$BUILD" models.json

echo "== done"
ls -l flange.ply elbow.obj valve.stl tee.off pump.dae fan.glb vessel.3ds models.json
