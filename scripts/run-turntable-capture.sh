#!/usr/bin/env bash
# The simulated turntable capture evaluation (not a test): every sample model scanned from 8
# views around it, registered, merged, compared with its CAD file (scripts/turntable_capture.py),
# then recognized in the recognition evaluation's scenes with the captured models in place of the
# CAD ones, next to the CAD models on the same scenes (recognition_eval --captured).
#   run-turntable-capture.sh [--init-error DEG] [--first F] [--scenes N]
# --init-error DEG registers from the turntable's angles off by DEG (as an encoder gives them;
# default: no initial poses). Scenes default to the held-out 1100-1199 (summary tables only).
# Builds in build-bench (ARTISAN_BENCH_BUILD); writes out/turntable/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/bench-build.sh
INIT=() FIRST=1100 SCENES=100
while [ $# -gt 0 ]; do
  case "$1" in
    --init-error) INIT=(--init-error "$2"); shift 2 ;;
    --first) FIRST=$2; shift 2 ;;
    --scenes) SCENES=$2; shift 2 ;;
    *) echo "run-turntable-capture: unknown argument $1" >&2; exit 2 ;;
  esac
done
bench_build artisan_cli recognition_eval
OUT=out/turntable
rm -rf "$OUT"
mkdir -p "$OUT"
python3 scripts/turntable_capture.py --artisan "$B/tools/artisan" --library samples/models \
  --out "$OUT" "${INIT[@]}" | tee "$OUT/capture.md"
for run in cad captured; do
  extra=()
  [ "$run" = captured ] && extra=(--captured "$OUT/captured")
  "$B/benchmarks/recognition_eval" --first "$FIRST" --scenes "$SCENES" "${extra[@]}" \
    > "$OUT/eval_$run.md" 2> "$OUT/eval_$run.log"
done
python3 - "$OUT" <<'PY'
import re, sys
out = sys.argv[1]
def rates(path):
    rows = {}
    for line in open(path):
        m = re.match(r"\| (\w+) \| [\d.]+ mm \| \d+ % \| (\d+) \| (\d+) \| ([\d.]+) % \|.*\| (\d+) \|$", line)
        if m:
            rows[m.group(1)] = (int(m.group(2)), int(m.group(3)), float(m.group(4)), int(m.group(5)))
    return rows
cad, cap = rates(f"{out}/eval_cad.md"), rates(f"{out}/eval_captured.md")
print("\n| model | objects | CAD model: recognized | captured model: recognized | difference | within 5 points | false positives (CAD, captured) |")
print("|---|---|---|---|---|---|---|")
missing = sorted(set(cad) ^ set(cap))
if missing:
    sys.exit(f"run-turntable-capture: no rate for {', '.join(missing)} in one of the runs")
for name in cad:
    n, a, ra, fa = cad[name]
    _, b, rb, fb = cap[name]
    print(f"| {name} | {n} | {a} ({ra:.1f} %) | {b} ({rb:.1f} %) | {rb - ra:+.1f} | {'yes' if rb >= ra - 5 else 'no'} | {fa}, {fb} |")
PY
