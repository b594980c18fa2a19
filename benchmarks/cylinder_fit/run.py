#!/usr/bin/env python3
"""How well does `artisan world fit` recover a pipe's radius and length?

The library holds one 0.40 m x 0.05 m (length x radius) "pipe" model
(make_pipe.py) and two distractors (samples/models elbow.obj, flange.ply).
Each seed composes a scene of 1-2 clutter cylinder SHAPES of other sizes
(radius 0.04-0.06 m, length 0.3-0.9 m; lying on the floor with a random yaw,
or standing), a floor and maybe an elbow or a flange, scans it with the
simulated laser rangefinder, recognizes every model of the library, and for
every detection of the pipe model runs `artisan world fit`. Each fit is
matched to the true cylinder it lies on and its radius, length, axis and
centre are compared with the truth. One row per true pipe (detected or not).

Writes OUTDIR/cylinder_fit.md and OUTDIR/results.json (and per seed
OUTDIR/seeds/seedNNNN/: the scene, the workspace with its scan, the
recognizer's and the fits' JSON).

Usage:
  run.py [OUTDIR] [--seeds 2000-2019] [--artisan PATH] [--threads 1] [--reuse-db]

`artisan index build` is not bit-reproducible (its kd-tree forest differs
from build to build although --seed is fixed), and the pipe model's pose
along a long pipe, and so the fit, depends on it: a rerun that rebuilds the
library can give somewhat different rows. --reuse-db keeps OUTDIR/library.db
when it exists, so that a rerun over the same OUTDIR repeats the numbers.

Python 3 standard library only.
"""
import argparse
import array
import json
import math
import os
import random
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
DEFAULT_OUT = os.path.join(ROOT, "out", "cylinder_fit")
DEFAULT_ARTISAN = os.path.join(ROOT, "build-tests", "tools", "artisan")
MODELS = os.path.join(ROOT, "samples", "models")

# Scene generator parameters (fixed before the held-out run).
PIPE_RADIUS_M = (0.04, 0.06)
PIPE_LENGTH_M = (0.30, 0.90)
P_STANDING = 0.4            # else lying on the floor, axis horizontal
P_DISTRACTOR = 0.6          # one elbow or flange model in the scene
PLACE_HALF_M = 0.25         # pipe / distractor centres within +-this of the look-at point (x, y)
GAP_M = 0.08                # least clearance between footprints
SENSOR_DIST_M = (1.5, 2.5)
SENSOR_AZIMUTH_DEG = (-155.0, -115.0)   # sensor seen from the scene centre
SENSOR_ELEVATION_DEG = (25.0, 40.0)
# Elbow (samples/models/elbow.obj, mm): x, y in [-40, 266] mm, z in +-113.9 mm.
ELBOW_Z_M = 0.114
ELBOW_FOOT_CENTRE_M = (0.113, 0.113)
ELBOW_FOOT_RADIUS_M = 0.22
# Flange (flange.ply, inch): x, y in +-125 mm, z in [0, 85] mm.
FLANGE_FOOT_RADIUS_M = 0.125

# Evaluation parameters.
MATCH_MAX_AXIS_DEG = 30.0   # a fit matches a true pipe only within this axis angle
MATCH_MAX_OFF_AXIS_M = 0.05 # ... and with its centre this close to the true axis segment
SURFACE_TOL_M = 0.005       # scan points this close to a true pipe's surface are "on" it
RADIUS_OK = 0.05            # |radius error| within 5 %
LENGTH_OK = 0.10            # |length error| within 10 %


# ---------------------------------------------------------------- small maths
def mat_vec(M, p):
    return [M[i][0] * p[0] + M[i][1] * p[1] + M[i][2] * p[2] + M[i][3] for i in range(3)]


def rot_vec(M, v):
    return [M[i][0] * v[0] + M[i][1] * v[1] + M[i][2] * v[2] for i in range(3)]


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def add(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def scale(a, s):
    return [a[0] * s, a[1] * s, a[2] * s]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    n = norm(a)
    return [a[0] / n, a[1] / n, a[2] / n]


def axis_angle_deg(a, b):
    """Angle between two lines (directions up to sign), degrees."""
    c = abs(dot(unit(a), unit(b)))
    return math.degrees(math.acos(min(1.0, c)))


def dist_to_segment(p, c, axis, length):
    t = max(-0.5 * length, min(0.5 * length, dot(sub(p, c), axis)))
    return norm(sub(p, add(c, scale(axis, t))))


def seg_seg_dist_2d(p0, p1, q0, q1):
    """Distance between two segments in the plane (points as (x, y))."""
    def pt_seg(p, a, b):
        ab = (b[0] - a[0], b[1] - a[1])
        l2 = ab[0] ** 2 + ab[1] ** 2
        t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / l2))
        return math.hypot(p[0] - a[0] - t * ab[0], p[1] - a[1] - t * ab[1])

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    d1, d2 = cross(q0, q1, p0), cross(q0, q1, p1)
    d3, d4 = cross(p0, p1, q0), cross(p0, p1, q1)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return 0.0
    return min(pt_seg(p0, q0, q1), pt_seg(p1, q0, q1), pt_seg(q0, p0, p1), pt_seg(q1, p0, p1))


def quantile(xs, q):
    """Linear interpolation between order statistics (numpy's default)."""
    xs = sorted(xs)
    if not xs:
        return float("nan")
    h = (len(xs) - 1) * q
    lo = math.floor(h)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (h - lo) * (xs[hi] - xs[lo])


# ------------------------------------------------------------ scene generator
def make_scene(seed):
    """A scene JSON for `artisan scan` and the true pipes (world frame)."""
    rng = random.Random(seed)
    look_at = [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(0.05, 0.15)]
    dist = rng.uniform(*SENSOR_DIST_M)
    az = math.radians(rng.uniform(*SENSOR_AZIMUTH_DEG))
    el = math.radians(rng.uniform(*SENSOR_ELEVATION_DEG))
    position = [look_at[0] + dist * math.cos(el) * math.cos(az),
                look_at[1] + dist * math.cos(el) * math.sin(az),
                look_at[2] + dist * math.sin(el)]
    objects = [{"shape": {"box_m": [4.0, 4.0, 0.02]}, "clutter": True, "name": "floor",
                "pose": {"translation_m": [0.0, 0.0, -0.01], "rotation_deg": [0, 0, 0]}}]
    footprints = []  # (p0, p1, radius) in x, y
    pipes = []

    def free(p0, p1, r):
        return all(seg_seg_dist_2d(p0, p1, q0, q1) >= r + s + GAP_M for q0, q1, s in footprints)

    n_pipes = rng.randint(1, 2)
    for k in range(n_pipes):
        radius = rng.uniform(*PIPE_RADIUS_M)
        length = rng.uniform(*PIPE_LENGTH_M)
        standing = rng.random() < P_STANDING
        for _ in range(200):
            yaw = rng.uniform(0.0, 360.0)
            cx = look_at[0] + rng.uniform(-PLACE_HALF_M, PLACE_HALF_M)
            cy = look_at[1] + rng.uniform(-PLACE_HALF_M, PLACE_HALF_M)
            if standing:
                p0 = p1 = (cx, cy)
            else:
                d = (math.cos(math.radians(yaw)), math.sin(math.radians(yaw)))
                p0 = (cx - 0.5 * length * d[0], cy - 0.5 * length * d[1])
                p1 = (cx + 0.5 * length * d[0], cy + 0.5 * length * d[1])
            if free(p0, p1, radius):
                break
        else:
            continue  # no room: fewer pipes
        footprints.append((p0, p1, radius))
        name = f"pipe{k + 1}"
        if standing:
            # A shape cylinder's local frame has its base at z = 0, axis +z.
            translation = [cx, cy, 0.0]
            rotation = [0.0, 0.0, yaw]
            centre = [cx, cy, 0.5 * length]
            axis = [0.0, 0.0, 1.0]
        else:
            # Ry(90) turns the local +z into world +x, then Rz(yaw).
            axis = [math.cos(math.radians(yaw)), math.sin(math.radians(yaw)), 0.0]
            translation = [p0[0], p0[1], radius]
            rotation = [0.0, 90.0, yaw]
            centre = [cx, cy, radius]
        objects.append({"shape": {"cylinder_m": [radius, length]}, "clutter": True, "name": name,
                        "pose": {"translation_m": translation, "rotation_deg": rotation}})
        pipes.append({"name": name, "radius_m": radius, "length_m": length,
                      "standing": standing, "yaw_deg": yaw,
                      "centre_world_m": centre, "axis_world": axis})
    if rng.random() < P_DISTRACTOR:
        model = rng.choice(["elbow", "flange"])
        for _ in range(200):
            yaw = rng.uniform(0.0, 360.0)
            cx = look_at[0] + rng.uniform(-PLACE_HALF_M, PLACE_HALF_M)
            cy = look_at[1] + rng.uniform(-PLACE_HALF_M, PLACE_HALF_M)
            if model == "elbow":
                c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
                fx, fy = ELBOW_FOOT_CENTRE_M
                foot = (cx + c * fx - s * fy, cy + s * fx + c * fy)
                r = ELBOW_FOOT_RADIUS_M
                z = ELBOW_Z_M
            else:
                foot, r, z = (cx, cy), FLANGE_FOOT_RADIUS_M, 0.0
            if free(foot, foot, r):
                footprints.append((foot, foot, r))
                objects.append({"model": model, "pose": {"translation_m": [cx, cy, z],
                                                         "rotation_deg": [0.0, 0.0, yaw]}})
                break
    scene = {"sensor": {"kind": "laser_scanner",
                        "pose": {"position": position, "look_at": look_at, "up": [0, 0, 1]}},
             "objects": objects}
    return scene, pipes


# ------------------------------------------------------------------ scan I/O
def read_arimg_points(path):
    """Sensor-frame points (x, y, z lists) of an .arimg range image."""
    with open(path, "rb") as f:
        magic = f.readline().decode("ascii").split()
        if magic[:2] != ["ARTISAN-RANGE-IMAGE", "1"]:
            raise ValueError(f"{path}: not an .arimg version 1")
        head = json.loads(f.readline().decode("utf-8"))
        w, h = head["width"], head["height"]
        ranges = array.array("f")
        ranges.frombytes(f.read(4 * w * h))
    if sys.byteorder != "little":
        ranges.byteswap()
    p = head["params"]
    pts = []
    for v in range(h):
        for u in range(w):
            r = ranges[v * w + u]
            if not math.isfinite(r):
                continue
            if head["kind"] == "laser_scanner":
                th = (u - (w - 1) / 2.0) * math.radians(p["fov_h_deg"]) / w
                ph = (v - (h - 1) / 2.0) * math.radians(p["fov_v_deg"]) / h
                ray = (math.cos(ph) * math.sin(th), math.sin(ph), math.cos(ph) * math.cos(th))
            else:
                x, y = (u - p["cx_px"]) / p["fx_px"], (v - p["cy_px"]) / p["fy_px"]
                n = math.sqrt(x * x + y * y + 1.0)
                ray = (x / n, y / n, 1.0 / n)
            pts.append((r * ray[0], r * ray[1], r * ray[2]))
    return pts


def on_cylinder(p, c, axis, radius, length, tol):
    """The axial coordinate of p when it lies within tol of the surface of the
    closed finite cylinder (centre c, unit axis), else None."""
    d = sub(p, c)
    t = dot(d, axis)
    if abs(t) > 0.5 * length + tol:
        return None
    d_rad = norm(sub(d, scale(axis, t))) - radius
    d_ax = abs(t) - 0.5 * length
    if d_rad <= 0 and d_ax <= 0:
        dist = min(-d_rad, -d_ax)
    elif d_ax <= 0:
        dist = d_rad
    elif d_rad <= 0:
        dist = d_ax
    else:
        dist = math.hypot(d_rad, d_ax)
    return t if dist <= tol else None


# ------------------------------------------------------------------- running
class Runner:
    def __init__(self, artisan, threads, log):
        self.artisan, self.threads, self.log = artisan, threads, log

    def run(self, args, capture=True):
        cmd = [self.artisan] + args
        self.log.write("$ " + " ".join(cmd) + "\n")
        self.log.flush()
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.log.write(p.stderr)
        if p.returncode != 0:
            self.log.write(p.stdout)
            raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()[-500:]}")
        return p.stdout


def build_db(r, out, reuse=False):
    db = os.path.join(out, "library.db")
    index_json = os.path.join(out, "library_index.json")
    if reuse and os.path.exists(db) and os.path.exists(index_json):
        with open(index_json) as f:
            return db, json.load(f)
    for suffix in ("", "-wal", "-shm"):
        if os.path.exists(db + suffix):
            os.remove(db + suffix)
    pipe_ply = os.path.join(out, "pipe.ply")
    subprocess.run([sys.executable, os.path.join(HERE, "make_pipe.py"), pipe_ply],
                   check=True, stdout=subprocess.DEVNULL)
    t = ["--threads", str(r.threads)]
    r.run(["import", pipe_ply, "--name", "pipe", "--unit", "m", "--db", db, "-q"] + t)
    r.run(["import", os.path.join(MODELS, "elbow.obj"), "--unit", "mm", "--db", db, "-q"] + t)
    r.run(["import", os.path.join(MODELS, "flange.ply"), "--unit", "in", "--db", db, "-q"] + t)
    index = json.loads(r.run(["index", "build", "--db", db, "-q", "--json"] + t))
    with open(index_json, "w") as f:
        json.dump(index, f, indent=1)
    return db, index


def run_seed(r, db, out, seed):
    W = os.path.join(out, "seeds", f"seed{seed:04d}")
    if os.path.exists(W):
        shutil.rmtree(W)
    scan_dir = os.path.join(W, "scans", f"s{seed}")
    os.makedirs(scan_dir)
    scene, pipes = make_scene(seed)
    scene_file = os.path.join(W, "scene.json")
    with open(scene_file, "w") as f:
        json.dump(scene, f, indent=1)
    r.run(["scan", scene_file, "--db", db, "--out", scan_dir, "--frames", "3", "--seed", str(seed)])
    truth_file = os.path.join(scan_dir, "truth.json")
    with open(truth_file) as f:
        truth = json.load(f)
    ws = os.path.join(W, "site.workspace")
    rec_file = os.path.join(W, "rec.json")
    t0 = time.time()
    r.run(["recognize", "--db", db, "--scene", os.path.join(scan_dir, "scan.arimg"), "--all",
           "--workspace", ws, "--truth", truth_file, "--json", rec_file,
           "--threads", str(r.threads)])
    rec_seconds = time.time() - t0
    detections = json.loads(r.run(["world", "list", "--workspace", ws, "--json"]))
    S2W = truth["sensor_to_world"]
    by_name = {o["model"]: o for o in truth["objects"]}

    # True pipes: from truth.json (sensor frame), checked against the scene's world pose.
    for p in pipes:
        o = by_name[p["name"]]
        M = o["model_to_sensor"]
        axis_s = [M[0][2], M[1][2], M[2][2]]
        centre_s = mat_vec(M, [0.0, 0.0, 0.5 * p["length_m"]])  # base at local z = 0
        check = mat_vec(S2W, centre_s)
        if norm(sub(check, p["centre_world_m"])) > 1e-6:
            raise RuntimeError(f"seed {seed} {p['name']}: truth centre {check} != scene {p['centre_world_m']}")
        p.update(centre_s=centre_s, axis_s=axis_s, occlusion=o["occlusion"],
                 visible_share=o["visible_area_sq_m"] / o["total_area_sq_m"], pixels=o["pixels"])

    # Visible axial extent of each true pipe in the scan.
    pts = read_arimg_points(os.path.join(scan_dir, "scan.arimg"))
    for p in pipes:
        ts = [t for t in (on_cylinder(q, p["centre_s"], p["axis_s"], p["radius_m"], p["length_m"],
                                      SURFACE_TOL_M) for q in pts) if t is not None]
        if ts:
            lo = max(-0.5 * p["length_m"], min(ts))
            hi = min(0.5 * p["length_m"], max(ts))
            p["visible_length_m"] = max(0.0, hi - lo)
        else:
            p["visible_length_m"] = 0.0
        p["scan_points_on"] = len(ts)

    fits = []
    for d in detections:
        if d["model"] != "pipe":
            continue
        try:
            fit = json.loads(r.run(["world", "fit", "--workspace", ws, "--detection", str(d["id"]),
                                    "--json"]))
        except RuntimeError as e:
            fits.append({"detection": d["id"], "score": d["score"], "error": str(e)})
            continue
        fit.update(detection=d["id"], score=d["score"])
        c_s, a_s = fit["centre_m"], unit(fit["axis"])
        fit["centre_world_m"] = mat_vec(S2W, c_s)
        fit["axis_world"] = rot_vec(S2W, a_s)
        # Diagnostics: share of the scan points on the fitted surface (3 mm,
        # within its length) that lie on the floor (world z < 5 mm) and on no
        # true pipe; how far the fitted segment runs past the true pipe's ends.
        on_fit = floor_only = 0
        for q in pts:
            dq = sub(q, c_s)
            t = dot(dq, a_s)
            if abs(t) > 0.5 * fit["length_m"]:
                continue
            if abs(norm(sub(dq, scale(a_s, t))) - fit["radius_m"]) > 0.003:
                continue
            on_fit += 1
            if mat_vec(S2W, q)[2] < 0.005 and not any(
                    on_cylinder(q, p["centre_s"], p["axis_s"], p["radius_m"], p["length_m"],
                                SURFACE_TOL_M) is not None for p in pipes):
                floor_only += 1
        fit["points_on_fit"] = on_fit
        fit["floor_share"] = floor_only / on_fit if on_fit else 0.0
        # Match: nearest true centre among pipes with a close axis and the
        # fitted centre near the true axis segment.
        best = None
        for p in pipes:
            ang = axis_angle_deg(a_s, p["axis_s"])
            off = dist_to_segment(fit["centre_world_m"], p["centre_world_m"], p["axis_world"],
                                  p["length_m"])
            dc = norm(sub(fit["centre_world_m"], p["centre_world_m"]))
            if ang <= MATCH_MAX_AXIS_DEG and off <= MATCH_MAX_OFF_AXIS_M and (best is None or dc < best[0]):
                best = (dc, ang, p)
        if best:
            dc, ang, p = best
            fit["match"] = p["name"]
            fit["centre_error_mm"] = 1000 * dc
            fit["axis_error_deg"] = ang
            # Ends of the fitted segment against the true one, along the true axis.
            tc = dot(sub(fit["centre_world_m"], p["centre_world_m"]), p["axis_world"])
            e1, e2 = tc - 0.5 * fit["length_m"], tc + 0.5 * fit["length_m"]
            fit["overhang_mm"] = 1000 * max(-0.5 * p["length_m"] - e1, e2 - 0.5 * p["length_m"])
        else:
            fit["match"] = None
        fits.append(fit)

    rows = []
    for p in pipes:
        mine = [f for f in fits if f.get("match") == p["name"]]
        row = {"seed": seed, "pipe": p["name"], "pose": "standing" if p["standing"] else "lying",
               "true_radius_m": p["radius_m"], "true_length_m": p["length_m"],
               "visible_length_m": p["visible_length_m"], "occlusion": p["occlusion"],
               "visible_share": p["visible_share"], "pixels": p["pixels"],
               "detections": len(mine), "detected": bool(mine)}
        if mine:
            f = max(mine, key=lambda f: f["score"])  # the best-scored detection's fit
            row.update(detection=f["detection"], fit_radius_m=f["radius_m"], fit_length_m=f["length_m"],
                       radius_error_mm=1000 * (f["radius_m"] - p["radius_m"]),
                       radius_error_pct=100 * (f["radius_m"] - p["radius_m"]) / p["radius_m"],
                       length_error_mm=1000 * (f["length_m"] - p["length_m"]),
                       length_error_pct=100 * (f["length_m"] - p["length_m"]) / p["length_m"],
                       length_vs_visible_mm=1000 * (f["length_m"] - p["visible_length_m"]),
                       axis_error_deg=f["axis_error_deg"], centre_error_mm=f["centre_error_mm"],
                       overhang_mm=f["overhang_mm"], floor_share=f["floor_share"],
                       status=f["status"], rounds=f["rounds"], rms_mm=1000 * f["rms_m"],
                       inliers=f["inliers"])
        rows.append(row)
    with open(rec_file) as f:
        rec = json.load(f)
    others = [{"model": d["model"], "score": d["score"], "error": d.get("error")}
              for d in rec["detections"] if d["model"] != "pipe"]
    return {"seed": seed, "scene": scene, "pipes": pipes, "fits": fits, "rows": rows,
            "other_detections": others, "recognize_seconds": rec_seconds,
            "distractor": [o["model"] for o in scene["objects"] if "model" in o]}


# ------------------------------------------------------------------- report
def fmt(x, spec, none="–"):
    return none if x is None else format(x, spec)


def summarize(rows):
    det = [r for r in rows if r["detected"]]
    ar = [abs(r["radius_error_mm"]) for r in det]
    arp = [abs(r["radius_error_pct"]) for r in det]
    al = [abs(r["length_error_mm"]) for r in det]
    alp = [abs(r["length_error_pct"]) for r in det]
    r_ok = [r for r in det if abs(r["radius_error_pct"]) <= 100 * RADIUS_OK]
    l_ok = [r for r in det if abs(r["length_error_pct"]) <= 100 * LENGTH_OK]
    both = [r for r in det if abs(r["radius_error_pct"]) <= 100 * RADIUS_OK
            and abs(r["length_error_pct"]) <= 100 * LENGTH_OK]
    n = len(rows)
    return {"pipes": n, "detected": len(det), "detected_share": len(det) / n if n else float("nan"),
            "radius_abs_error_mm_median": quantile(ar, 0.5), "radius_abs_error_mm_p90": quantile(ar, 0.9),
            "radius_abs_error_pct_median": quantile(arp, 0.5), "radius_abs_error_pct_p90": quantile(arp, 0.9),
            "length_abs_error_mm_median": quantile(al, 0.5), "length_abs_error_mm_p90": quantile(al, 0.9),
            "length_abs_error_pct_median": quantile(alp, 0.5), "length_abs_error_pct_p90": quantile(alp, 0.9),
            "length_vs_visible_abs_mm_median": quantile([abs(r["length_vs_visible_mm"]) for r in det], 0.5),
            "length_vs_visible_abs_mm_p90": quantile([abs(r["length_vs_visible_mm"]) for r in det], 0.9),
            "at_round_cap": sum(1 for r in det if r["rounds"] >= 8),
            "floor_share_over_5pct": sum(1 for r in det if r["floor_share"] > 0.05),
            "overhang_over_50mm": sum(1 for r in det if r["overhang_mm"] > 50),
            "radius_within_5pct": len(r_ok), "length_within_10pct": len(l_ok), "both_within": len(both)}


def report(results, summary, seeds, cmdline, index):
    L = []
    L.append("# Cylinder fit of the scale-parameterized pipe model\n")
    L.append(f"Seeds {seeds[0]}-{seeds[-1]} ({len(seeds)} scenes). Command: `{cmdline}`\n")
    L.append("Library: `pipe` (closed cylinder, radius 50 mm, length 400 mm, benchmarks/cylinder_fit/"
             "make_pipe.py), `elbow` (elbow.obj, mm), `flange` (flange.ply, in); index "
             f"`{index.get('params_key')}`. Scenes: 1-2 clutter cylinder shapes, radius "
             f"{1000*PIPE_RADIUS_M[0]:.0f}-{1000*PIPE_RADIUS_M[1]:.0f} mm, length "
             f"{1000*PIPE_LENGTH_M[0]:.0f}-{1000*PIPE_LENGTH_M[1]:.0f} mm, standing (p = {P_STANDING}) "
             "or lying on a floor box with a random yaw, maybe an elbow or flange; perceptron laser "
             f"(256 x 256, 30 deg) {SENSOR_DIST_M[0]}-{SENSOR_DIST_M[1]} m away, elevation "
             f"{SENSOR_ELEVATION_DEG[0]:.0f}-{SENSOR_ELEVATION_DEG[1]:.0f} deg; `scan --frames 3 --seed SEED`, "
             "`recognize --all`, `world fit` on every `pipe` detection. A fit is matched to the true "
             f"cylinder whose axis is within {MATCH_MAX_AXIS_DEG:.0f} deg and whose axis segment is within "
             f"{1000*MATCH_MAX_OFF_AXIS_M:.0f} mm of the fitted centre (the nearest true centre among those); "
             "a pipe with several matched detections is reported by its best-scored one.\n")
    L.append("Columns: r, L true radius and length; vis L = the axial extent of the scan points within "
             f"{1000*SURFACE_TOL_M:.0f} mm of the true surface (the most a fit could see); occl = truth's "
             "occlusion (1 - visible area / total area), vis = visible area share; det = pipe detections "
             "matched; L-vis = fitted length - vis L; axis = axis angle error; ctr = distance between fitted and true centres; over = "
             "how far the fitted segment runs past the true pipe's farther end (negative: short of it); "
             "floor = share of the scan points on the fitted surface (3 mm) that are floor, on no pipe.\n")
    hdr = ["seed", "pipe", "pose", "r mm", "L mm", "vis L mm", "occl", "vis", "det", "fit r mm",
           "fit L mm", "r err mm", "r err %", "L err mm", "L err %", "L-vis mm", "axis deg", "ctr mm", "over mm",
           "floor", "status", "rounds", "rms mm"]
    L.append("| " + " | ".join(hdr) + " |")
    L.append("|" + "|".join("---" for _ in hdr) + "|")
    for res in results:
        for r in res["rows"]:
            d = r["detected"]
            g = (lambda k, s: fmt(r.get(k), s)) if d else (lambda k, s: "–")
            L.append("| " + " | ".join([
                str(r["seed"]), r["pipe"], r["pose"], f"{1000*r['true_radius_m']:.1f}",
                f"{1000*r['true_length_m']:.0f}", f"{1000*r['visible_length_m']:.0f}",
                f"{r['occlusion']:.2f}", f"{r['visible_share']:.2f}", str(r["detections"]),
                fmt(1000 * r["fit_radius_m"], ".1f") if d else "–",
                fmt(1000 * r["fit_length_m"], ".0f") if d else "–",
                g("radius_error_mm", "+.1f"), g("radius_error_pct", "+.1f"),
                g("length_error_mm", "+.0f"), g("length_error_pct", "+.1f"),
                g("length_vs_visible_mm", "+.0f"),
                g("axis_error_deg", ".1f"), g("centre_error_mm", ".0f"), g("overhang_mm", "+.0f"),
                g("floor_share", ".2f"), r.get("status", "not detected") if d else "not detected",
                g("rounds", "d"), g("rms_mm", ".2f")]) + " |")
    s = summary
    L.append("\n## Summary\n")
    L.append(f"- pipes: {s['pipes']}, detected: {s['detected']} ({100*s['detected_share']:.0f} %)")
    L.append(f"- |radius error| (detected): median {s['radius_abs_error_mm_median']:.2f} mm "
             f"({s['radius_abs_error_pct_median']:.1f} %), 90th percentile {s['radius_abs_error_mm_p90']:.2f} mm "
             f"({s['radius_abs_error_pct_p90']:.1f} %)")
    L.append(f"- |length error| (detected): median {s['length_abs_error_mm_median']:.0f} mm "
             f"({s['length_abs_error_pct_median']:.1f} %), 90th percentile {s['length_abs_error_mm_p90']:.0f} mm "
             f"({s['length_abs_error_pct_p90']:.1f} %)")
    if s["detected"]:
        L.append(f"- |fitted length - visible length| (detected): median {s['length_vs_visible_abs_mm_median']:.0f} mm, "
                 f"90th percentile {s['length_vs_visible_abs_mm_p90']:.0f} mm")
        L.append(f"- fits that ran all 8 growth rounds: {s['at_round_cap']} of {s['detected']}; fits with more than "
                 f"5 % of their surface points on the floor: {s['floor_share_over_5pct']}; fits running more than "
                 f"50 mm past a true end: {s['overhang_over_50mm']}")
    n, k = s["pipes"], s["detected"]

    def share(x):
        return f"{x} of {k} detected ({100*x/k:.0f} %), {x} of {n} pipes ({100*x/n:.0f} %)" if k else "–"
    L.append(f"- radius within 5 %: {share(s['radius_within_5pct'])}")
    L.append(f"- length within 10 %: {share(s['length_within_10pct'])}")
    L.append(f"- both: {share(s['both_within'])}")
    L.append("- percentiles interpolate linearly between order statistics; errors are fit - truth.")
    unmatched = [(res["seed"], f) for res in results for f in res["fits"] if not f.get("match")]
    dup = [(res["seed"], r["pipe"], r["detections"]) for res in results for r in res["rows"] if r["detections"] > 1]
    L.append(f"- pipe detections matching no true pipe (false or far off): {len(unmatched)}"
             + ("" if not unmatched else ": " + "; ".join(
                 f"seed {sd} det {f['detection']}" + (f" (fit error)" if "error" in f else
                 f" centre world ({', '.join(f'{c:.2f}' for c in f['centre_world_m'])}) m, r {1000*f['radius_m']:.1f} mm, L {1000*f['length_m']:.0f} mm")
                 for sd, f in unmatched)))
    L.append(f"- pipes with more than one matched detection: {len(dup)}"
             + ("" if not dup else ": " + ", ".join(f"seed {a} {b} ({c})" for a, b, c in dup)))
    others = [(res["seed"], o["model"]) for res in results for o in res["other_detections"]]
    L.append(f"- other detections (elbow / flange): {len(others)}; distractors placed: "
             f"{sum(len(res['distractor']) for res in results)}")
    return "\n".join(L) + "\n"


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            seeds.extend(range(int(a), int(b) + 1))
        else:
            seeds.append(int(part))
    return seeds


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default=DEFAULT_OUT)
    ap.add_argument("--seeds", default="2000-2019", help="e.g. 1-5 or 2000-2019 or 3,7")
    ap.add_argument("--artisan", default=DEFAULT_ARTISAN)
    ap.add_argument("--threads", type=int, default=1, help="threads of artisan (0 = all cores)")
    ap.add_argument("--reuse-db", action="store_true",
                    help="use OUTDIR/library.db as it is when it exists (reproducible reruns)")
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    seeds = parse_seeds(a.seeds)
    cmdline = " ".join(["python3", os.path.relpath(os.path.abspath(__file__), ROOT)] + sys.argv[1:])
    with open(os.path.join(out, "run.log"), "w") as log:
        r = Runner(a.artisan, a.threads, log)
        db, index = build_db(r, out, a.reuse_db)
        results = []
        for seed in seeds:
            res = run_seed(r, db, out, seed)
            results.append(res)
            for row in res["rows"]:
                print(f"seed {seed} {row['pipe']}: " + (
                    f"r {1000*row['true_radius_m']:.1f} -> {1000*row['fit_radius_m']:.1f} mm, "
                    f"L {1000*row['true_length_m']:.0f} -> {1000*row['fit_length_m']:.0f} mm"
                    if row["detected"] else "not detected"), file=sys.stderr)
    rows = [row for res in results for row in res["rows"]]
    summary = summarize(rows)
    md = report(results, summary, seeds, cmdline, index)
    with open(os.path.join(out, "cylinder_fit.md"), "w") as f:
        f.write(md)
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump({"seeds": seeds, "command": cmdline, "index": index, "summary": summary,
                   "rows": rows, "seeds_detail": results}, f, indent=1)
    print(md)


if __name__ == "__main__":
    main()
