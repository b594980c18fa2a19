#!/usr/bin/env python3
"""The library scaling benchmark (scripts/run-library-scaling.sh): generated libraries of
10, 100 and 1,000 models, each built by parallel `artisan import` processes writing one
database, indexed (`artisan index build`), scanned (`artisan scan --random`, scenes drawn
from the library) and recognized with the index (`recognize --all`), with brute force over
the same stacks (`--index off`), and with only the scene's true models selected.

Prints markdown tables: per library size the build (import wall time, index build time and
peak memory, database size), and per mode the recognition rate, false positives per scene,
matching time per scene point, time per scene and peak memory. Every figure is measured
here; nothing is copied in."""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

BIN = 0.0166  # the shared bin size (m): the samples' median mesh resolution


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, **kw)


def timed(cmd, log=None):
    """Runs cmd under /usr/bin/time -v: (wall s, peak MB, stdout)."""
    t0 = time.monotonic()
    p = subprocess.run(["/usr/bin/time", "-v"] + cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.stderr.write(p.stderr[-3000:])
        raise SystemExit(f"failed: {' '.join(cmd)}")
    peak = 0.0
    for line in p.stderr.splitlines():
        if "Maximum resident set size" in line:
            peak = int(line.split()[-1]) / 1024.0
    if log:
        with open(log, "w") as f:
            f.write(p.stderr)
    return wall, peak, p.stdout


def build_library(art, variants, n, db, jobs):
    manifest = json.load(open(os.path.join(variants, "variants.json")))[:n]
    files = "\n".join(os.path.join(variants, m["file"]) for m in manifest) + "\n"
    t0 = time.monotonic()
    # Processes writing one database: WAL and a busy timeout queue the writers.
    subprocess.run(f"xargs -P {jobs} -n 10 {art} import --db {db} --unit m --bin-size {BIN} -q"
                   " > /dev/null", input=files, text=True, shell=True, check=True)
    return time.monotonic() - t0


def scene_truth(path):
    return [o["model"] for o in json.load(open(path))["objects"] if not o.get("clutter", False)
            and not o["model"].startswith("clutter") and o["model"] != "floor"]


def recognize(art, db, scene, extra):
    wall, peak, out = timed([art, "recognize", "--db", db, "--scene", scene["scan"], "--truth",
                             scene["truth"], "--json", "-", "--threads", "2"] + extra)
    j = json.loads(out)
    objects = len(scene["models"])
    found = objects - len(j["missed"])
    wrong = sum(1 for d in j["detections"] if not (d.get("error") or {}).get("correct"))
    t = j["timing_s"]
    return {"objects": objects, "found": found, "wrong": wrong, "wall": wall, "peak": peak,
            "match": t["match"], "points": max(1, j["sampled_points"]),
            "recognize": t["spin"] + t["match"] + t["group"] + t["verify"] + t["load_models"],
            "load": t["load_models"]}


def summarize(rows):
    objects = sum(r["objects"] for r in rows)
    return {"scenes": len(rows), "objects": objects,
            "rate": 100.0 * sum(r["found"] for r in rows) / max(1, objects),
            "fp": sum(r["wrong"] for r in rows) / max(1, len(rows)),
            "match_us": 1e6 * statistics.median(r["match"] / r["points"] for r in rows),
            "match_s": statistics.median(r["match"] for r in rows),
            "recognize_s": statistics.median(r["recognize"] for r in rows),
            "wall_s": statistics.median(r["wall"] for r in rows),
            "peak_mb": max(r["peak"] for r in rows)}


def write_report(out, build_rows, rec_rows, final=False):
    """The tables (to stdout when final) and results.json, after every step."""
    lines = ["| models | images | rows stored | components | import (2 processes) | index build "
             "(with near-symmetries) | index peak memory | database |",
             "|---|---|---|---|---|---|---|---|"]
    for n, imp, idx, mb, size, info in build_rows:
        imp_text = "-" if imp is None else f"{imp:.0f} s"
        lines.append(f"| {n} | {info['images']} | {info['rows']} "
                     f"({100 * info['rows'] / info['images']:.1f} %) | {info['dims']} | "
                     f"{imp_text} | {idx:.1f} s | {mb:.0f} MB | {size:.0f} MB |")
    lines += ["", "| models | matching | scenes | objects | found | false positives / scene | "
              "matching per scene point | matching per scene | recognition per scene | "
              "wall per scene | peak memory |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for n, name, s, _ in rec_rows:
        lines.append(f"| {n} | {name} | {s['scenes']} | {s['objects']} | {s['rate']:.1f} % | "
                     f"{s['fp']:.2f} | {s['match_us']:.1f} us | {s['match_s']:.3f} s | "
                     f"{s['recognize_s']:.2f} s | {s['wall_s']:.2f} s | {s['peak_mb']:.0f} MB |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "tables.md"), "w") as f:
        f.write(text)
    if final:
        sys.stdout.write(text)
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump({"build": [{"models": n, "import_s": i, "index_s": x, "index_peak_mb": m,
                              "db_mb": sz, "index": info} for n, i, x, m, sz, info in build_rows],
                   "recognition": [{"models": n, "mode": name, "summary": s, "scenes": rows}
                                   for n, name, s, rows in rec_rows]}, f, indent=1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--artisan", required=True)
    ap.add_argument("--variants-tool", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--sizes", default="10,100,1000")
    ap.add_argument("--scenes", type=int, default=30)
    ap.add_argument("--first", type=int, default=1000, help="first scene seed")
    ap.add_argument("--brute-max", type=int, default=100,
                    help="brute force only for libraries up to this size")
    ap.add_argument("--brute-scenes", type=int, default=0,
                    help="scenes for brute force above --brute-max (0 = none)")
    ap.add_argument("--jobs", type=int, default=2, help="import processes")
    ap.add_argument("--reduction-off-at", type=int, default=100,
                    help="also recognize with an index without the symmetric reduction for "
                         "this library size (0 = not)")
    a = ap.parse_args()
    sizes = [int(s) for s in a.sizes.split(",")]
    os.makedirs(a.out, exist_ok=True)
    variants = os.path.join(a.out, "variants")
    run([a.variants_tool, "--count", str(max(sizes)), "--out", variants])
    build_rows, rec_rows = [], []
    for n in sizes:
        db = os.path.join(a.out, f"lib{n}.db")
        for suffix in ("", "-wal", "-shm"):
            if os.path.exists(db + suffix):
                os.remove(db + suffix)
        print(f"library of {n}: importing...", file=sys.stderr, flush=True)
        import_s = build_library(a.artisan, variants, n, db, a.jobs)
        print(f"library of {n}: indexing...", file=sys.stderr, flush=True)
        index_s, index_mb, out = timed([a.artisan, "index", "build", "--db", db, "--bin-size",
                                        str(BIN), "--json", "-q"])
        info = json.loads(out)
        run([a.artisan, "db", "check", "--db", db], stdout=subprocess.DEVNULL)
        size_mb = sum(os.path.getsize(db + s) for s in ("", "-wal") if os.path.exists(db + s)) / 1e6
        build_rows.append((n, import_s, index_s, index_mb, size_mb, info))
        scenes = []
        for k in range(a.scenes):
            seed = a.first + k
            d = os.path.join(a.out, f"scenes{n}", str(seed))
            run([a.artisan, "scan", "--random", "--models", "3", "--db", db, "--seed", str(seed),
                 "--out", d], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            scenes.append({"scan": os.path.join(d, "scan.arimg"),
                           "truth": os.path.join(d, "truth.json"),
                           "models": scene_truth(os.path.join(d, "truth.json"))})
        modes = [("index, --all", lambda s: ["--all"], a.scenes)]
        if n <= a.brute_max:
            modes.append(("brute force, --all", lambda s: ["--all", "--index", "off"], a.scenes))
        elif a.brute_scenes > 0:
            modes.append(("brute force, --all", lambda s: ["--all", "--index", "off"],
                          a.brute_scenes))
        modes.append(("true models only", lambda s: ["--models", ",".join(sorted(set(
            s["models"]))), "--index", "off"], a.scenes))
        for name, args, count in modes:
            print(f"library of {n}: {name}...", file=sys.stderr, flush=True)
            rows = [recognize(a.artisan, db, s, args(s)) for s in scenes[:count]]
            rec_rows.append((n, name, summarize(rows), rows))
            write_report(a.out, build_rows, rec_rows)
        if n == a.reduction_off_at:
            # The same library indexed with every image stored.
            full = os.path.join(a.out, f"lib{n}_full.db")
            run(["cp", db, full])
            for suffix in ("-wal", "-shm"):
                if os.path.exists(db + suffix):
                    run(["cp", db + suffix, full + suffix])
            idx_s, idx_mb, out = timed([a.artisan, "index", "build", "--db", full, "--bin-size",
                                        str(BIN), "--duplicate-distance", "0", "--json", "-q"])
            build_rows.append((f"{n}, every image", None, idx_s, idx_mb,
                               os.path.getsize(full) / 1e6, json.loads(out)))
            print(f"library of {n}: index without the reduction...", file=sys.stderr, flush=True)
            rows = [recognize(a.artisan, full, s, ["--all"]) for s in scenes]
            rec_rows.append((n, "index without the symmetric reduction, --all", summarize(rows),
                             rows))
            write_report(a.out, build_rows, rec_rows)
    write_report(a.out, build_rows, rec_rows, final=True)


if __name__ == "__main__":
    main()
