#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 into BUILD_DIR and runs each for SECONDS (default 30):
# the mesh readers, the element and landmark files, `pipeline` (small degenerate meshes through
# field -> Reeb graph -> skeleton -> segmentation; seeds written by fuzz/make_pipeline_corpus.py)
# and `signature_blob` (the shape library's blob decoders).
# Usage: fuzz/run.sh BUILD_DIR [SECONDS] [TARGET...]
# Seeds come from fuzz/corpus/<target>/ (read-only), dictionaries from fuzz/dict/<target>.dict; new
# inputs go to BUILD_DIR/fuzz-corpus/<target>/, crashes to BUILD_DIR/fuzz-artifacts/, logs to
# BUILD_DIR/fuzz-<target>.log. Exits non-zero if any target crashes, leaks or times out.
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: $0 BUILD_DIR [SECONDS] [TARGET...]" >&2
  exit 2
fi
build=$(realpath -m "$1")
seconds=${2:-30}
shift $(( $# >= 2 ? 2 : 1 ))
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then targets=(off obj ply stl elements landmarks roundtrip pipeline signature_blob); fi
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

CC=clang-14 CXX=clang++-14 cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DREEBSHAPE_FUZZ=ON -DREEBSHAPE_BUILD_TESTS=OFF >/dev/null
ninja -C "$build" -j2 "${targets[@]/#/fuzz_}"

mkdir -p "$build/fuzz-artifacts"
# UndefinedBehaviorSanitizer only prints and goes on unless told to stop: make its reports findings.
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
failed=()
for t in "${targets[@]}"; do
  corpus="$build/fuzz-corpus/$t"
  mkdir -p "$corpus"
  dict=()
  if [[ -f "$src/fuzz/dict/$t.dict" ]]; then dict=(-dict="$src/fuzz/dict/$t.dict"); fi
  echo "== fuzz_$t for ${seconds}s"
  if ! "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
      "${dict[@]}" -artifact_prefix="$build/fuzz-artifacts/$t-" "$corpus" "$src/fuzz/corpus/$t" \
      2>"$build/fuzz-$t.log"; then
    failed+=("$t")
    tail -n 40 "$build/fuzz-$t.log" >&2
  else
    grep -E "^stat::number_of_executed_units|^Done " "$build/fuzz-$t.log" || true
  fi
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "FAILED: ${failed[*]} (inputs in $build/fuzz-artifacts)" >&2
  exit 1
fi
echo "all fuzz targets ran ${seconds}s without findings"
