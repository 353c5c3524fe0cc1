#!/usr/bin/env bash
# The pipeline's tips (feature points) and articulations (constriction and junction contours of the
# skeleton) against the hand-placed landmarks of the research shapes: `reebshape eval-landmarks`
# on every shape with a .vts (190 of the 200; method: docs/landmarks.md).
#
# Data: ../shared/data/research/shapes-dev.tar.xz and landmarks-dev.tar.xz (relative to the
# repository), unpacked once into BUILD_DIR/bench/shapes-dev and BUILD_DIR/bench/landmarks-dev
# (bench/shapes_dev.sh; the .unpacked markers say they are complete). When an archive is absent and
# not unpacked already, the script says so and exits 0.
#
# Writes OUT_DIR/landmarks.txt (the command, the commit, the table), OUT_DIR/landmarks.json
# (reebshape.eval-landmarks/1, per shape which landmarks were missed and how far) and
# OUT_DIR/landmarks.md (the per-class table as markdown, for docs/landmarks.md).
#
# Usage: bench/run_landmarks.sh BUILD_DIR OUT_DIR [more eval-landmarks options, e.g. --radius 0.05]
#   environment: JOBS=1 (meshes run at once; the results do not depend on it)
#                NO_BUILD=1 (use the reebshape already in BUILD_DIR)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
if [ $# -lt 2 ]; then
  echo "usage: bench/run_landmarks.sh BUILD_DIR OUT_DIR [eval-landmarks options]" >&2
  exit 2
fi
BUILD=$1
OUT=$2
shift 2
JOBS=${JOBS:-1}
case "$BUILD" in /*) ;; *) BUILD=$ROOT/$BUILD ;; esac
case "$OUT" in /*) ;; *) OUT=$PWD/$OUT ;; esac

. bench/shapes_dev.sh
unpack_shapes_dev run_landmarks "$BUILD" || exit 0
unpack_landmarks_dev run_landmarks "$BUILD" || exit 0
for d in "$SHAPES/meshes" "$LANDMARKS"; do
  [ -d "$d" ] || { echo "run_landmarks: no folder $d" >&2; exit 1; }
done
mkdir -p "$OUT"

if [ -z "${NO_BUILD:-}" ]; then
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$BUILD" --target reebshape_cli -j 1 >/dev/null
fi

cmd=("$BUILD/reebshape" -q eval-landmarks --meshes "$SHAPES/meshes" --landmarks "$LANDMARKS"
  --classes "$SHAPES/classes.csv" -j "$JOBS" --json "$OUT/landmarks.json" "$@")
echo "run_landmarks: ${cmd[*]}" >&2
{
  echo "# $(git -C "$ROOT" rev-parse --short HEAD)$(git -C "$ROOT" diff --quiet HEAD -- src apps || echo ' (with uncommitted changes)'), $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "# bench/run_landmarks.sh $BUILD $OUT $*"
  "${cmd[@]}"
} | tee "$OUT/landmarks.txt"

python3 - "$OUT/landmarks.json" >"$OUT/landmarks.md" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
def f(x, digits=3):
    return "-" if x is None else f"{x:.{digits}f}"
def frac(a, b):
    return f"{a}/{b}" if b else "-"
print("| class | shapes | tips found | tip recall | tip precision | joints found | joint recall | "
      "articulations / shape | class count | ratio | tip d/D | joint d/D |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
def row(name, r, count):
    p = f(r["tip_precision"])
    if name not in ("micro", "macro") and r["precision_counts"] and r["tip_precision"] is not None:
        p += " *"
    print(f"| {name} | {r['shapes']} | {frac(r['tips_found'], r['tips'])} | {f(r['tip_recall'])} | {p} | "
          f"{frac(r['joints_found'], r['joints'])} | {f(r['joint_recall'])} | {f(r['articulations_per_shape'], 1)} | "
          f"{count} | {f(r['articulation_ratio'], 2)} | {f(r['tip_distance_median'])} | {f(r['joint_distance_median'])} |")
for c in d["classes"]:
    row(c["class"], c, c["class_articulations"] or "-")
row("micro", d["overall"]["micro"], "-")
row("macro", d["overall"]["macro"], "-")
m, M = d["overall"]["micro"], d["overall"]["macro"]
print()
print(f"Tip precision over every class with tip landmarks: micro {f(m['tip_precision_all'])}, "
      f"macro {f(M['tip_precision_all'])}. {len(d['shapes'])} shapes, {d['seconds']:.0f} s.")
EOF
echo "run_landmarks: wrote $OUT/landmarks.txt, landmarks.json, landmarks.md" >&2
