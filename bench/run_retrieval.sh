#!/usr/bin/env bash
# The retrieval benchmark on the 200 development shapes (SHREC 2007 watertight, 20 classes of 10):
# every shape a query against the other 199, for reebshape's Reeb pattern matching, the Hungarian
# baseline, HBA and D2 side by side, with the Princeton Shape Benchmark's statistics; then the
# library at scale (bench_retrieval: 10,000 variants, queries against them).
#
# Data: ../shared/data/research/shapes-dev.tar.xz, unpacked once into BUILD_DIR/bench/shapes-dev
# (shared with the other benchmarks; the .unpacked marker says it is complete). Without it the
# script says so and exits 0.
#
# Steps (STEPS="index eval scale", the default, picks them):
#   index: `reebshape index add OUT/dev.db <200 meshes> --classes classes.csv -j 2` (timed: shapes/s)
#   eval:  per method, `reebshape index matrix` then `reebshape eval-retrieval` (OUT/<method>.json,
#          .txt, pr_<method>.png); also the parts alone (--global-weight 0) and the three unfoldings
#          (bench_retrieval --unfoldings: OUT/unfoldings.md) and partial queries (--partial: OUT/partial.md)
#   scale: bench_retrieval with COUNT variants (default 10000; resumable: OUT/library_<COUNT>.db)
#
# Usage: bench/run_retrieval.sh BUILD_DIR OUT_DIR   (environment: COUNT, NO_BUILD=1, STEPS)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
if [ $# -ne 2 ]; then
  echo "usage: bench/run_retrieval.sh BUILD_DIR OUT_DIR" >&2
  exit 2
fi
BUILD=$1
OUT=$2
COUNT=${COUNT:-10000}
STEPS=${STEPS:-index eval scale}
case "$BUILD" in /*) ;; *) BUILD=$ROOT/$BUILD ;; esac
case "$OUT" in /*) ;; *) OUT=$PWD/$OUT ;; esac

. bench/shapes_dev.sh
unpack_shapes_dev run_retrieval "$BUILD" || exit 0
mkdir -p "$OUT"

if [ -z "${NO_BUILD:-}" ]; then
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DREEBSHAPE_BUILD_BENCH=ON \
      -DREEBSHAPE_BUILD_TESTS=OFF -DREEBSHAPE_PYTHON=OFF >/dev/null
  fi
  cmake --build "$BUILD" --target reebshape_cli bench_retrieval >/dev/null
fi
CLI=$BUILD/reebshape
MESHES=()
while IFS=, read -r id _; do
  [ "$id" = model_id ] && continue
  MESHES+=("$SHAPES/meshes/$id.off")
done <"$SHAPES/classes.csv"

run_index() {
  rm -f "$OUT/dev.db" "$OUT/dev.db-wal" "$OUT/dev.db-shm"
  local start end
  start=$(date +%s.%N)
  "$CLI" index add "$OUT/dev.db" "${MESHES[@]}" --classes "$SHAPES/classes.csv" -j 2 2>"$OUT/index.log"
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" -v n="${#MESHES[@]}" \
    'BEGIN { printf "index add: %d shapes in %.1f s (%.2f shapes/s, 2 threads)\n", n, e - s, n / (e - s) }' |
    tee "$OUT/index.txt"
  "$CLI" index info "$OUT/dev.db" | tee -a "$OUT/index.txt"
}

evaluate() {  # name, then the options of `index matrix`
  local name=$1
  shift
  "$CLI" index matrix "$OUT/dev.db" -o "$OUT/$name.csv" "$@"
  "$CLI" eval-retrieval --distances "$OUT/$name.csv" --classes "$SHAPES/classes.csv" -o "$OUT/$name.json" \
    --png "$OUT/pr_$name.png" >"$OUT/$name.txt"
  printf '%-26s ' "$name"
  grep -m1 "mean of queries" "$OUT/$name.txt"
}

run_eval() {
  for method in reeb-pattern hungarian hba d2; do
    evaluate "$method" --method "$method"
  done
  for method in reeb-pattern hungarian hba; do
    evaluate "$method-parts" --method "$method" --global-weight 0
  done
  "$BUILD/bench/bench_retrieval" "$SHAPES" --unfoldings | tee "$OUT/unfoldings.md"
  "$BUILD/bench/bench_retrieval" "$SHAPES" --partial | tee "$OUT/partial.md"
}

run_scale() {
  "$BUILD/bench/bench_retrieval" "$SHAPES" "$OUT/library_$COUNT.db" --count "$COUNT" | tee "$OUT/scale.md"
}

for step in $STEPS; do
  case $step in
    index) run_index ;;
    eval) run_eval ;;
    scale) run_scale ;;
    *) echo "run_retrieval: unknown step $step" >&2; exit 2 ;;
  esac
done
