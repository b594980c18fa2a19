# Sourced by the evaluation scripts (bash): bench_build [--peers] TARGET... installs the missing
# Debian packages (scripts/install-deps.sh, with --peers the peer libraries too) and builds the
# targets in Release in $B (ARTISAN_BENCH_BUILD, default build-bench), benchmarks on.
B=${ARTISAN_BENCH_BUILD:-build-bench}
bench_build() {
  local deps=()
  if [ "${1:-}" = "--peers" ]; then deps=(--peers); shift; fi
  ./scripts/install-deps.sh "${deps[@]}"
  cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release -DARTISAN_BUILD_BENCHMARKS=ON \
    > "$B-configure.log" 2>&1 || { cat "$B-configure.log"; return 1; }
  rm -f "$B-configure.log"
  cmake --build "$B" -j2 --target "$@"
}
