#!/usr/bin/env bash
# The held-out recognition evaluation (docs/evaluation.md): recognition_eval at default recognizer
# flags on the sets below, one after another under nice, against the held-out targets
# (--targets heldout). Each set's markdown table goes to out/heldout/SET.md (and is printed), its
# summary to SET.json; SET.log has the model-building lines and, for held-out scenes (1000-1199),
# only a counter: the program prints no per-scene line for them, and this script passes none of
# --verbose, --probe or --dump-dir. Nobody looks at held-out scenes one by one until a change is
# fixed. Scenes 1000-1049 decided the ablation of docs/evaluation.md, so the sets take the next
# ones (1050-1099).
#
#   scripts/run-heldout-eval.sh                    # every set
#   scripts/run-heldout-eval.sh heldout-noisy-site # only the named sets
#
# Builds recognition_eval in build-bench (ARTISAN_BENCH_BUILD names another build directory), or
# uses ARTISAN_EVAL_BIN when it is set (no build). ARTISAN_EVAL_OUT names another output
# directory.
set -euo pipefail
cd "$(dirname "$0")/.."

declare -A ARGS=(
  # (a) the tuning part of the default combination, for reference
  [reference]="--first 0 --scenes 50"
  # (b)-(e) held out
  [heldout-noisy-site]="--library samples/heldout_models --scanner noisy_laser --layout site --first 1050 --scenes 50"
  [heldout-perceptron-site]="--library samples/heldout_models --scanner perceptron --layout site --first 1050 --scenes 50"
  [heldout-depth-site]="--library samples/heldout_models --scanner depth_camera_640 --layout site --first 1050 --scenes 30"
  [samples-noisy-site]="--library samples/models --scanner noisy_laser --layout site --first 1050 --scenes 50"
)
ORDER=(reference heldout-noisy-site heldout-perceptron-site heldout-depth-site samples-noisy-site)
SETS=("$@")
[ ${#SETS[@]} -gt 0 ] || SETS=("${ORDER[@]}")
for s in "${SETS[@]}"; do
  [ -n "${ARGS[$s]:-}" ] || { echo "unknown set '$s' (sets: ${ORDER[*]})" >&2; exit 2; }
done

BIN=${ARTISAN_EVAL_BIN:-}
if [ -z "$BIN" ]; then
  B=${ARTISAN_BENCH_BUILD:-build-bench}
  ./scripts/install-deps.sh
  cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release -DARTISAN_BUILD_BENCHMARKS=ON \
    -DARTISAN_BUILD_TESTS=OFF > "$B-configure.log" 2>&1 || { cat "$B-configure.log"; exit 1; }
  rm -f "$B-configure.log"
  nice -n 10 cmake --build "$B" -j2 --target recognition_eval
  BIN=$B/benchmarks/recognition_eval
fi

OUT=${ARTISAN_EVAL_OUT:-out/heldout}
mkdir -p "$OUT"
for s in "${SETS[@]}"; do
  # shellcheck disable=SC2086  # the arguments are words
  cmd="$BIN --targets heldout ${ARGS[$s]}"
  echo "## $s: $cmd ($(date -u +%Y-%m-%dT%H:%MZ))"
  nice -n 10 $cmd --json "$OUT/$s.json" > "$OUT/$s.md" 2> "$OUT/$s.log"
  cat "$OUT/$s.md"
  echo
done
