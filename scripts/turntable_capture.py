#!/usr/bin/env python3
"""The simulated turntable capture of scripts/run-turntable-capture.sh
(python3 standard library only).

  turntable_capture.py --artisan BIN --library DIR --out OUT [--views 8]
      [--frames 3] [--scanner perceptron] [--elevation 30] [--models a,b]

For each library model of DIR/models.json (role "model"):
  1. a scene of the model standing on a floor, the sensor at the scanner's
     stand-off (farther for a model the field of view would not hold), at
     --elevation degrees above the floor, looking at the model's centre;
  2. `artisan scan --turntable N`: N views around it, their true poses in
     views.json and each view's truth.json;
  3. `artisan register` of the N views (--remove-planes): with no initial
     poses, or with --init-error DEG from the turntable's angles as an
     encoder would give them (`register --init`: each view's true pose off
     by a turn of DEG about the turntable's axis through the model's centre,
     alternately one way and the other); its poses checked against
     views.json;
  4. `artisan merge` at those poses (--remove-planes);
  5. `artisan compare` of the merged mesh with the CAD file, mapped into the
     CAD frame by the first view's true pose (truth.json's model_to_sensor).
Writes OUT/captured/models.json (each merged mesh with "to_model", the first
view's true sensor -> model pose) for `recognition_eval --captured`, and
prints a markdown table.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

SCALE = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254, "ft": 0.3048}
STANDOFF = {"perceptron": 1.5, "noisy_laser": 2.5, "depth_camera_640": 1.5}
FOV_DEG = {"perceptron": 30.0, "noisy_laser": 40.0, "depth_camera_640": 43.0}


def run(cmd, out=None):
    res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if res.returncode != 0:
        sys.exit(f"turntable_capture: {' '.join(cmd)} failed ({res.returncode}):\n{res.stderr}")
    if out:
        with open(out, "w") as f:
            f.write(res.stdout)
    return res.stdout


def inverse(P):
    R = [row[:3] for row in P[:3]]
    t = [P[i][3] for i in range(3)]
    Rt = [[R[j][i] for j in range(3)] for i in range(3)]
    ti = [-sum(Rt[i][k] * t[k] for k in range(3)) for i in range(3)]
    return [Rt[i] + [ti[i]] for i in range(3)] + [[0.0, 0.0, 0.0, 1.0]]


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def apply(P, p):
    return [sum(P[i][k] * p[k] for k in range(3)) + P[i][3] for i in range(3)]


def pose_error(have, want, c):
    """Rotation (deg) of have^-1 want, and how far the two poses place the
    point c of the view (the model's centre), m."""
    D = matmul(inverse(have), want)
    tr = D[0][0] + D[1][1] + D[2][2]
    rot = math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1) / 2))))
    return rot, math.dist(apply(have, c), apply(want, c))


def scene_for(entry, scanner, elevation_deg):
    s = SCALE[entry["unit"]]
    lo = [v * s for v in entry["bbox_file_coords"]["min"]]
    hi = [v * s for v in entry["bbox_file_coords"]["max"]]
    lift = -lo[2]  # stands on the floor (z = 0)
    centre = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (hi[2] - lo[2]) / 2]
    diag = math.dist(lo, hi)
    fit = 0.6 * diag / math.tan(math.radians(FOV_DEG[scanner] / 2))
    d = max(STANDOFF[scanner], fit)
    e = math.radians(elevation_deg)
    position = [centre[0] + d * math.cos(e), centre[1], centre[2] + d * math.sin(e)]
    return {
        "scanner": scanner,
        "sensor": {"kind": "pinhole" if scanner.startswith("depth") else "laser_scanner",
                   "pose": {"position": position, "look_at": centre, "up": [0, 0, 1]}},
        "objects": [
            {"model": entry["name"], "pose": {"translation_m": [0, 0, lift],
                                               "rotation_deg": [0, 0, 0]}},
            {"shape": {"box_m": [4.0, 4.0, 0.02]}, "clutter": True, "name": "floor",
             "pose": {"translation_m": [0, 0, -0.01], "rotation_deg": [0, 0, 0]}}]}


def capture(a, entry, lib_db, out):
    name = entry["name"]
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "scene.json"), "w") as f:
        json.dump(scene_for(entry, a.scanner, a.elevation), f, indent=1)
    tt = os.path.join(d, "turntable")
    run([a.artisan, "scan", os.path.join(d, "scene.json"), "--db", lib_db, "--out", tt,
         "--turntable", str(a.views), "--frames", str(a.frames), "--scanner", a.scanner])
    with open(os.path.join(tt, "views.json")) as f:
        truth = json.load(f)["views"]
    views = [os.path.join(tt, v["file"]) for v in truth]
    sc = SCALE[entry["unit"]]
    centre = [sc * (lo + hi) / 2 for lo, hi in zip(entry["bbox_file_coords"]["min"],
                                                  entry["bbox_file_coords"]["max"])]
    model_to_view = []
    for t in truth:
        with open(os.path.join(tt, os.path.dirname(t["file"]), "truth.json")) as f:
            model_to_view.append(
                [o for o in json.load(f)["objects"] if o["model"] == name][0]["model_to_sensor"])
    init = []
    if a.init_error is not None:
        rows = []
        for k, v in enumerate(truth):
            ang = math.radians(a.init_error * (1 if k % 2 else -1)) if k else 0.0
            # The turntable's axis (the model's z, upright) through its centre,
            # in view k's frame: model -> view, turn about z, view -> model.
            c, s_ = math.cos(ang), math.sin(ang)
            m = [[1, 0, 0, -centre[0]], [0, 1, 0, -centre[1]], [0, 0, 1, -centre[2]], [0, 0, 0, 1]]
            turn = matmul(inverse(m), matmul([[c, -s_, 0, 0], [s_, c, 0, 0], [0, 0, 1, 0],
                                              [0, 0, 0, 1]], m))
            off = matmul(model_to_view[k], matmul(turn, inverse(model_to_view[k])))
            rows.append({"file": v["file"], "pose": matmul(v["pose"], off)})
        with open(os.path.join(tt, "init.json"), "w") as f:
            json.dump({"views": rows}, f)
        init = ["--init", os.path.join(tt, "init.json")]
    t0 = time.perf_counter()
    run([a.artisan, "register", *views, "--remove-planes", *init, "--out",
         os.path.join(d, "poses.json"), "--json", "-q"], os.path.join(d, "register.json"))
    t_reg = time.perf_counter() - t0
    with open(os.path.join(d, "poses.json")) as f:
        have = [v["pose"] for v in json.load(f)["views"]]
    errs = [pose_error(h, t["pose"], apply(m2v, centre))
            for h, t, m2v in zip(have, truth, model_to_view)]
    t0 = time.perf_counter()
    merged = os.path.join(d, "merged.ply")
    mj = json.loads(run([a.artisan, "merge", *views, "--poses", os.path.join(d, "poses.json"),
                         "--remove-planes", "--out", merged, "--json", "-q"]))
    t_merge = time.perf_counter() - t0
    with open(os.path.join(tt, "view00", "truth.json")) as f:
        model_to_first = [o for o in json.load(f)["objects"] if o["model"] == name][0]["model_to_sensor"]
    to_model = inverse(model_to_first)
    with open(os.path.join(d, "to_model.json"), "w") as f:
        json.dump({"pose": to_model}, f)
    cj = json.loads(run([a.artisan, "compare", merged, os.path.join(a.library, entry["file"]),
                         "--reference-unit", entry["unit"], "--pose",
                         os.path.join(d, "to_model.json"), "--within", str(a.within), "--json"]))
    return {"name": name, "file": os.path.relpath(merged, os.path.join(out, "captured")),
            "unit": "m", "to_model": to_model,
            "rot_deg": max(e[0] for e in errs), "trans_m": max(e[1] for e in errs),
            "register_s": t_reg, "merge_s": t_merge, "voxel_m": mj["voxel_m"],
            "vertices": mj["vertices"], "accuracy": cj["mesh_to_reference"],
            "completeness": cj["reference_to_mesh"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--artisan", required=True)
    ap.add_argument("--library", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--views", type=int, default=8)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--scanner", default="perceptron", choices=sorted(STANDOFF))
    ap.add_argument("--elevation", type=float, default=30.0, help="degrees above the floor")
    ap.add_argument("--within", type=float, default=0.005,
                    help="completeness: share of the CAD surface within this of the mesh, m")
    ap.add_argument("--init-error", type=float, default=None,
                    help="register from the turntable's angles off by this, degrees "
                         "(default: no initial poses)")
    ap.add_argument("--models", default="", help="comma-separated names (default: all)")
    a = ap.parse_args()
    with open(os.path.join(a.library, "models.json")) as f:
        entries = [e for e in json.load(f) if e.get("role", "model") == "model"]
    if a.models:
        want = a.models.split(",")
        entries = [e for e in entries if e["name"] in want]
    os.makedirs(os.path.join(a.out, "captured"), exist_ok=True)
    lib_db = os.path.join(a.out, "lib.db")
    if os.path.exists(lib_db):
        os.remove(lib_db)
    for e in entries:
        run([a.artisan, "import", os.path.join(a.library, e["file"]), "--name", e["name"],
             "--unit", e["unit"], "--db", lib_db, "-q"])
    rows = []
    for e in entries:
        print(f"capturing {e['name']} ...", file=sys.stderr, flush=True)
        rows.append(capture(a, e, lib_db, a.out))
    with open(os.path.join(a.out, "captured", "models.json"), "w") as f:
        json.dump([{k: r[k] for k in ("name", "file", "unit", "to_model")} for r in rows], f,
                  indent=1)
    with open(os.path.join(a.out, "capture.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print(f"| model | worst view pose error (at the model's centre) | voxel | merged to CAD: median / 95 % | CAD within "
          f"{1000 * a.within:g} mm of the merge | register + merge |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['name']} | {r['rot_deg']:.2f} deg, {1000 * r['trans_m']:.1f} mm | "
              f"{1000 * r['voxel_m']:.1f} mm | {1000 * r['accuracy']['median_m']:.2f} / "
              f"{1000 * r['accuracy']['p95_m']:.2f} mm | "
              f"{100 * r['completeness']['share_within']:.0f} % | "
              f"{r['register_s']:.1f} + {r['merge_s']:.1f} s |")


if __name__ == "__main__":
    main()
