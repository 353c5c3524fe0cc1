#!/usr/bin/env bash
# The segmentation benchmark on the research shapes (Princeton segmentation benchmark models):
# candidates' .seg files side by side in OUT_DIR, then the evaluation against the human ones.
#
# Data: ../shared/data/research/shapes-dev.tar.xz (relative to the repository), unpacked once into
# BUILD_DIR/bench/shapes-dev (where bench_reeb and run_skeleton.sh unpack it; the .unpacked marker
# says it is complete). When neither the archive nor an unpacked copy is there, the script says so
# and exits 0. The models are those with human segmentations, i.e. a folder shapes/seg/<id>/ (190
# of the 200; the springs have none); the mesh is shapes/meshes/<id>.off.
#
# Steps (one function each, called at the bottom in this order):
#   1. run_cgal_sdf: BUILD_DIR/bench/seg_cgal_sdf (CGAL's SDF segmentation, default parameters:
#      k = 5 clusters, smoothing lambda 0.26) writes OUT_DIR/cgal_sdf/<id>.seg, per-model times to
#      OUT_DIR/cgal_sdf.times.csv and its log to OUT_DIR/cgal_sdf.log, then a summary line.
#   2. run_reebshape_segment_all: `reebshape segment-all` into OUT_DIR/reebshape and, K per model from nseg.csv, OUT_DIR/reebshape_k.
#   3. run_eval_seg: `reebshape eval-seg` over the three candidates and the human and one-segment baselines (OUT_DIR/eval.txt, eval.json).
#   4. run_timing: one model per class, reebshape (5 runs) and CGAL's SDF (3 runs) one at a time, medians.
#   STEPS="sdf reebshape eval timing" (the default) picks steps.
#
# Usage: bench/run_segmentation.sh BUILD_DIR OUT_DIR
#   environment: JOBS=2 (meshes segmented at a time by seg_cgal_sdf)
#                NO_BUILD=1 (use the binaries already in BUILD_DIR)
# A model CGAL cannot take (see bench/seg_cgal_sdf.cpp: e.g. faces Surface_mesh refuses) gets no
# .seg file; it is listed in the log and in the CSV's error column, and the script goes on.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
if [ $# -ne 2 ]; then
  echo "usage: bench/run_segmentation.sh BUILD_DIR OUT_DIR" >&2
  exit 2
fi
BUILD=$1
OUT=$2
JOBS=${JOBS:-2}
case "$BUILD" in /*) ;; *) BUILD=$ROOT/$BUILD ;; esac
case "$OUT" in /*) ;; *) OUT=$PWD/$OUT ;; esac

. bench/shapes_dev.sh
unpack_shapes_dev run_segmentation "$BUILD" || exit 0
if [ ! -d "$SHAPES/seg" ] || [ ! -d "$SHAPES/meshes" ]; then
  echo "run_segmentation: $SHAPES has no seg/ and meshes/ folders" >&2
  exit 1
fi

# The models with human segmentations, by id.
MODELS=()
while IFS= read -r id; do
  if [ -f "$SHAPES/meshes/$id.off" ]; then
    MODELS+=("$id")
  else
    echo "run_segmentation: $SHAPES/seg/$id has no mesh $SHAPES/meshes/$id.off: skipped" >&2
  fi
done < <(find "$SHAPES/seg" -mindepth 1 -maxdepth 1 -xtype d -printf '%f\n' | sort -n)
[ "${#MODELS[@]}" -gt 0 ] || { echo "run_segmentation: no segmented models in $SHAPES" >&2; exit 1; }
mkdir -p "$OUT"

# ---- build
if [ -z "${NO_BUILD:-}" ]; then
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DREEBSHAPE_BUILD_BENCH=ON \
      -DREEBSHAPE_BUILD_TESTS=OFF >/dev/null
  fi
  # One job: a CGAL program takes ~1.5 GB to compile.
  cmake --build "$BUILD" --target seg_cgal_sdf -j 1 >/dev/null
  cmake --build "$BUILD" --target reebshape_cli >/dev/null
fi

# ---- 1. CGAL's SDF segmentation
run_cgal_sdf() {
  local bin=$BUILD/bench/seg_cgal_sdf dir=$OUT/cgal_sdf times=$OUT/cgal_sdf.times.csv log=$OUT/cgal_sdf.log
  [ -x "$bin" ] || { echo "run_segmentation: no $bin" >&2; return 1; }
  local files=() id status=0
  for id in "${MODELS[@]}"; do files+=("$SHAPES/meshes/$id.off"); done
  mkdir -p "$dir"
  echo "run_segmentation: CGAL SDF on ${#MODELS[@]} models, $JOBS at a time ($(date -u '+%Y-%m-%d %H:%M UTC'), load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  local t0 t1
  t0=$(date +%s.%N)
  "$bin" --out "$dir" --times "$times" --jobs "$JOBS" "${files[@]}" 2>"$log" || status=$?
  t1=$(date +%s.%N)
  # Exit status 1: some models failed (listed in the log); anything else is the program's failure.
  if [ "$status" -ne 0 ] && [ "$status" -ne 1 ]; then
    echo "run_segmentation: seg_cgal_sdf exited with $status (see $log)" >&2
    return 1
  fi
  grep 'FAILED' "$log" >&2 || true
  python3 - "$times" "$(awk "BEGIN { print $t1 - $t0 }")" "$JOBS" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
wall, jobs = float(sys.argv[2]), sys.argv[3]
ok = [r for r in rows if not r["error"]]
n = len(ok)
mean = lambda k: sum(float(r[k]) for r in ok) / n if n else float("nan")
segments = sum(int(r["segments"]) for r in ok)
small = sum(int(r["small_segments"]) for r in ok)
print(f"cgal_sdf: {n} of {len(rows)} models segmented ({len(rows) - n} failed), {wall:.0f} s wall clock on "
      f"{jobs} jobs; per model: {mean('faces'):.0f} faces, {mean('seconds'):.2f} s "
      f"({mean('cpu_seconds'):.2f} s CPU), {mean('segments'):.1f} segments; "
      f"{sum(int(r['segments']) == 1 for r in ok)} models left whole; "
      f"{small / segments if segments else float('nan'):.0%} of the segments under 1 % of the area")
EOF
}

# ---- 2. reebshape's segmentation: the method's own count, and K per model from nseg.csv
run_reebshape_segment_all() {
  local bin=$BUILD/reebshape files=() id
  [ -x "$bin" ] || { echo "run_segmentation: no $bin" >&2; return 1; }
  for id in "${MODELS[@]}"; do files+=("$SHAPES/meshes/$id.off"); done
  echo "run_segmentation: reebshape segment-all on ${#MODELS[@]} models, one at a time (timing)" >&2
  "$bin" -q segment-all -j 1 -o "$OUT/reebshape" "${files[@]}"
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(f\"reebshape: {d['meshes']-d['failed']} of {d['meshes']} models, {d['mean_faces']:.0f} faces, {d['mean_seconds']:.3f} s, {d['mean_segments']:.1f} segments per model\")" "$OUT/reebshape/segment-all.json"
  "$bin" -q segment-all -j "$JOBS" -o "$OUT/reebshape_k" --segments-csv "$SHAPES/nseg.csv" "${files[@]}"
}

# ---- 3. evaluation: every candidate and the baselines, in one run
run_eval_seg() {
  "$BUILD/reebshape" eval-seg --meshes "$SHAPES/meshes" --human "$SHAPES/seg" --classes "$SHAPES/classes.csv" \
    --candidate "$OUT/reebshape" --name reebshape --candidate "$OUT/reebshape_k" --name reebshape-K \
    --candidate "$OUT/cgal_sdf" --name cgal-sdf --baseline human --baseline one-segment \
    --jobs "$JOBS" -o "$OUT/eval.json" | tee "$OUT/eval.txt"
}

# ---- 4. time, side by side on one core: the first segmented model of each class, reebshape
# (segment-all -j 1, end to end per model: read, field, graph, skeleton, segmentation) REPEAT
# times and CGAL's SDF (sdf_values + segmentation) REPEAT_SDF times; medians per model.
run_timing() {
  local repeat=${REPEAT:-5} repeat_sdf=${REPEAT_SDF:-3} files=() seen="" id cls r
  for id in "${MODELS[@]}"; do
    cls=$(awk -F, -v id="$id" '$1 == id { print $2 }' "$SHAPES/classes.csv")
    case " $seen " in *" $cls "*) ;; *) seen="$seen $cls"; files+=("$SHAPES/meshes/$id.off") ;; esac
  done
  mkdir -p "$OUT/timing"
  for r in $(seq "$repeat"); do
    "$BUILD/reebshape" -q segment-all -j 1 -o "$OUT/timing/reebshape_$r" "${files[@]}"
  done
  for r in $(seq "$repeat_sdf"); do
    "$BUILD/bench/seg_cgal_sdf" --jobs 1 --out "$OUT/timing/sdf_$r" --times "$OUT/timing/sdf_$r.csv" "${files[@]}" 2>/dev/null
  done
  python3 - "$OUT/timing" "$repeat" "$repeat_sdf" <<'EOF2'
import csv, json, statistics, sys, os
d, rep, rep_sdf = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
ours, faces = {}, {}
for r in range(1, rep + 1):
    for x in json.load(open(os.path.join(d, f"reebshape_{r}", "segment-all.json")))["results"]:
        if "seconds" in x:
            k = os.path.basename(x["file"]); ours.setdefault(k, []).append(x["seconds"]); faces[k] = x["faces"]
sdf = {}
for r in range(1, rep_sdf + 1):
    for x in csv.DictReader(open(os.path.join(d, f"sdf_{r}.csv"))):
        if not x["error"]:
            sdf.setdefault(os.path.basename(x["mesh"]), []).append(float(x["seconds"]))
print("| model | faces | reebshape s (median of %d) | CGAL SDF s (median of %d) | ratio |" % (rep, rep_sdf))
print("|---|---|---|---|---|")
ro, rs = [], []
for k in sorted(ours, key=lambda k: int(k.split('.')[0])):
    o = statistics.median(ours[k]); s = statistics.median(sdf.get(k, [float('nan')]))
    ro.append(o); rs.append(s)
    print(f"| {k} | {faces[k]} | {o:.3f} | {s:.2f} | {s / o:.1f}x |")
print(f"| mean | {sum(faces.values()) / len(faces):.0f} | {sum(ro) / len(ro):.3f} | {sum(rs) / len(rs):.2f} | {sum(rs) / sum(ro):.1f}x |")
EOF2
}

# STEPS picks the steps (default all four); CGAL's SDF takes ~10 minutes on the 2 cores, and
# REUSE_SDF=1 keeps an earlier $OUT/cgal_sdf.
STEPS=${STEPS:-sdf reebshape eval timing}
case " $STEPS " in *" sdf "*)
  if [ -n "${REUSE_SDF:-}" ] && [ -d "$OUT/cgal_sdf" ]; then
    echo "run_segmentation: reusing $OUT/cgal_sdf" >&2
  else
    run_cgal_sdf
  fi ;;
esac
case " $STEPS " in *" reebshape "*) run_reebshape_segment_all ;; esac
case " $STEPS " in *" eval "*) run_eval_seg ;; esac
case " $STEPS " in *" timing "*) run_timing ;; esac
