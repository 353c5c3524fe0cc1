#!/usr/bin/env bash
# The overhead of the Python call over the C++ call: run_pipeline up to the skeleton (the
# library's defaults) on a generated 100k-face mesh, from C++ (bench_python_overhead) and from
# Python (rs.skeleton, time.perf_counter), ROUNDS rounds alternating the two processes (each
# process: one warm-up run, then RUNS measured runs), medians over all measured runs; then the
# time to get the vertex/face arrays against the mesh's size. Prints markdown tables.
# Usage: bench/run_python.sh [BUILD] [ROUNDS] [RUNS]   (defaults: build-py 4 2)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build-py}
ROUNDS=${2:-4}
RUNS=${3:-2}
PY=/usr/bin/python3
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" --target reebshape_cli _reebshape bench_python_overhead >/dev/null
MESH="$BUILD/bench_hand_100k.off"
[ -f "$MESH" ] || "$BUILD/reebshape" -q generate hand --faces 100000 -o "$MESH"
export PYTHONPATH="$PWD/$BUILD/python"
faces=$($PY -c "import reebshape as rs, sys; print(rs.read_mesh(sys.argv[1]).face_count)" "$MESH")

times=$(mktemp)
trap 'rm -f "$times"' EXIT
for _ in $(seq "$ROUNDS"); do
  "$BUILD/python/bench_python_overhead" "$MESH" --runs "$RUNS" --warmup 1 >>"$times"
  $PY bench/python_overhead.py pipeline "$MESH" --runs "$RUNS" --warmup 1 >>"$times"
done
echo "run_pipeline up to the skeleton, generated hand of $faces faces, $((ROUNDS * RUNS)) runs each" \
  "(load average before: $(cut -d' ' -f1-3 /proc/loadavg)):"
echo
$PY bench/python_overhead.py summary "$times"
echo
echo "Vertex and face arrays (rs.Mesh(V, F) of random data; best of 5 x 20000 accesses):"
echo
$PY bench/python_overhead.py arrays
