#!/usr/bin/env python3
"""Helpers of scripts/run-bunny-eval.sh (python3 standard library only).

  bunny_eval.py poses BUN_CONF ZIPPER.ply POSES.json
      Prints the table of `artisan register`'s poses (each view into the
      first view's frame) against bun.conf's, relative to the first view:
      the rotation error and the distance moved by bun_zipper's centroid.

  bunny_eval.py frame-pose BUN_CONF SCAN OUT.json
      Writes {"pose": 4 x 4} mapping SCAN's frame into bun_zipper's (the
      world of bun.conf), for `artisan compare --pose` of a mesh kept in that
      scan's frame (as `artisan merge` keeps the first view's).

  bunny_eval.py table [--model NAME] [--frame SCAN] BUN_CONF ZIPPER.ply ROWS...
      Prints the table of pose errors. Each ROW is SCAN,REPORT.json,REPORT.txt:
      the scan file name of bun.conf, `artisan recognize --json` and its text
      report (--hypotheses). --model names the detected model (default
      bunny); --frame says that the model is in that scan's frame (a model
      captured from it) rather than in bun_zipper's.

Pose convention (../shared/data/bunny/README.md): a bun.conf line
`bmesh FILE tx ty tz qx qy qz qw` maps the scan to the world (the frame of
bun_zipper.ply, the model) as p_world = R(q)^T p_scan + t, so the true
model -> scan pose is p_scan = R(q) (p_world - t). The rotation error is the
angle of R_detected R_true^T; the translation error is the distance between
the model's centroid (mean of bun_zipper's vertices) placed by the two poses,
as artisan's pose_error() measures it.
"""
import json
import math
import re
import sys


def ply_header(lines):
    end = lines.index("end_header")
    count = {}
    for line in lines[:end]:
        words = line.split()
        if words[:1] == ["element"]:
            count[words[1]] = int(words[2])
    return end, count


def quat_matrix(qx, qy, qz, qw):
    n = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    w, x, y, z = qw / n, qx / n, qy / n, qz / n
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def apply(R, t, p):
    return [sum(R[i][k] * p[k] for k in range(3)) + t[i] for i in range(3)]


def compose(A, B):
    """(R, t) of applying B, then A."""
    RA, tA = A
    RB, tB = B
    R = [[sum(RA[i][k] * RB[k][j] for k in range(3)) for j in range(3)]
         for i in range(3)]
    return R, apply(RA, tA, tB)


def inverse(A):
    R, t = A
    Rt = [[R[j][i] for j in range(3)] for i in range(3)]
    return Rt, [-v for v in apply(Rt, [0, 0, 0], t)]


def read_conf(conf):
    """bun.conf's poses: scan name -> (R, t) of world -> scan, p_scan = R (p_world - t)."""
    truth = {}
    with open(conf) as f:
        for line in f:
            w = line.split()
            if w[:1] == ["bmesh"]:
                tx, ty, tz, qx, qy, qz, qw = map(float, w[2:9])
                R = quat_matrix(qx, qy, qz, qw)
                truth[w[1]] = (R, [-v for v in apply(R, [0, 0, 0], [tx, ty, tz])])
    return truth


def zipper_centroid(zipper):
    """The mean of bun_zipper.ply's vertices (world frame)."""
    with open(zipper) as f:
        lines = f.read().split("\n")
    end, count = ply_header(lines)
    verts = [[float(v) for v in lines[i].split()[:3]]
             for i in range(end + 1, end + 1 + count["vertex"])]
    return [sum(p[k] for p in verts) / len(verts) for k in range(3)]


def table(conf, zipper, rows, model="bunny", frame=None):
    truth = read_conf(conf)
    if frame is not None:
        # The model is in scan `frame`'s frame: model -> scan j is
        # (world -> j) after (frame -> world).
        back = inverse(truth[frame])
        truth = {k: compose(v, back) for k, v in truth.items()}
    c = zipper_centroid(zipper)
    if frame is not None:  # bun_zipper's centroid in the model's frame
        c = apply(*inverse(back), c)

    print("| scan | detections | rotation error (deg) | translation error (mm) "
          "| matched | within 1 mm and 1 deg |")
    print("|---|---|---|---|---|---|")
    passed = 0
    for row in rows:
        parts = row.split(",")
        scan, report, text = parts[:3]
        with open(report) as f:
            d = json.load(f)
        dets = [x for x in d["detections"] if x["model"] == model]
        if not dets:
            # The best verified hypothesis of the --hypotheses list (the
            # first after "N hypotheses verified:") and why it was refused.
            why = "no hypothesis verified"
            with open(text) as f:
                listed = False
                for line in f:
                    if line.rstrip().endswith("hypotheses verified:"):
                        listed = True
                        continue
                    m = re.search(r"matched\s+([\d.]+)%.*?"
                                  r"(?:free-space ([\d.]+))?\s+group\s+\d+"
                                  r"\s+(.*)$", line) if listed else None
                    if m:
                        why = f"best hypothesis {m.group(1)} % matched, " \
                              f"refused: {m.group(3).strip()}"
                        if m.group(2):
                            why += f" (conflict {m.group(2)})"
                        break
            print(f"| {scan} | 0 | - | - | - | no: {why} |")
            continue
        P = dets[0]["pose"]
        Rd = [row[:3] for row in P[:3]]
        td = [P[k][3] for k in range(3)]
        Rt, tt = truth[scan]
        tr = sum(Rd[i][k] * Rt[i][k] for i in range(3) for k in range(3))
        rot = math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1) / 2))))
        trans = 1000 * math.dist(apply(Rd, td, c), apply(Rt, tt, c))
        ok = rot <= 1.0 and trans <= 1.0
        passed += ok
        print(f"| {scan} | {len(dets)} | {rot:.3f} | {trans:.3f} | "
              f"{100 * dets[0]['matched_fraction']:.1f} % | "
              f"{'yes' if ok else 'no'} |")
    print(f"\n{passed} of {len(rows)} scans within 1 mm and 1 degree.")


def poses(conf, zipper, poses_json):
    truth = read_conf(conf)
    c = zipper_centroid(zipper)
    with open(poses_json) as f:
        views = json.load(f)["views"]
    names = [v["file"].split("/")[-1] for v in views]
    first = truth[names[0]]
    print("| view | rotation error (deg) | translation error (mm) | within 0.5 deg and 1 mm |")
    print("|---|---|---|---|")
    passed = 0
    for name, v in zip(names, views):
        # true view -> first: (world -> first) after (view -> world)
        want = compose(first, inverse(truth[name]))
        P = v["pose"]
        have = ([row[:3] for row in P[:3]], [P[k][3] for k in range(3)])
        tr = sum(have[0][i][k] * want[0][i][k] for i in range(3) for k in range(3))
        rot = math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1) / 2))))
        seen = apply(*truth[name], c)  # the centroid in the view's frame
        trans = 1000 * math.dist(apply(*have, seen), apply(*want, seen))
        ok = rot <= 0.5 and trans <= 1.0
        passed += ok
        print(f"| {name} | {rot:.3f} | {trans:.3f} | {'yes' if ok else 'no'} |")
    print(f"\n{passed} of {len(views)} views within 0.5 degrees and 1 mm.")


def frame_pose(conf, scan, out):
    R, t = inverse(read_conf(conf)[scan])  # scan -> world
    pose = [R[i] + [t[i]] for i in range(3)] + [[0.0, 0.0, 0.0, 1.0]]
    with open(out, "w") as f:
        json.dump({"pose": pose}, f, indent=2)


if __name__ == "__main__":
    if sys.argv[1:2] == ["frame-pose"] and len(sys.argv) == 5:
        frame_pose(sys.argv[2], sys.argv[3], sys.argv[4])
        sys.exit(0)
    if sys.argv[1:2] == ["poses"] and len(sys.argv) == 5:
        poses(sys.argv[2], sys.argv[3], sys.argv[4])
        sys.exit(0)
    args = sys.argv[2:]
    opts = {}
    while args[:1] and args[0] in ("--model", "--frame") and len(args) > 1:
        opts[args[0][2:]] = args[1]
        args = args[2:]
    if sys.argv[1:2] == ["table"] and len(args) >= 3:
        table(args[0], args[1], args[2:], **opts)
    else:
        sys.exit(__doc__)
