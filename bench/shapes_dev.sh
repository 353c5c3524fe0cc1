# Sourced by the bench scripts: unpack_shapes_dev NAME BUILD_DIR unpacks
# ../shared/data/research/shapes-dev.tar.xz once into BUILD_DIR/bench/shapes-dev (the .unpacked
# marker says it is complete; bench_reeb unpacks there too) and sets SHAPES_DIR and SHAPES
# (its shapes/ folder). Returns 1, saying so, when the archive is absent (academic-use data, never
# in the repository: a fresh clone has no ../shared).
unpack_shapes_dev() {
  local name=$1 build=$2
  local archive
  archive=$(dirname "${BASH_SOURCE[0]}")/../../shared/data/research/shapes-dev.tar.xz
  SHAPES_DIR=$build/bench/shapes-dev
  SHAPES=$SHAPES_DIR/shapes
  if [ -f "$SHAPES_DIR/.unpacked" ]; then return 0; fi
  if [ ! -f "$archive" ]; then
    echo "$name: no $archive (../shared/data absent): nothing to do" >&2
    return 1
  fi
  echo "$name: unpacking $archive into $SHAPES_DIR" >&2
  mkdir -p "$SHAPES_DIR"
  tar -xJf "$archive" -C "$SHAPES_DIR"
  echo ok >"$SHAPES_DIR/.unpacked"
}
