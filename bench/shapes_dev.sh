# Sourced by the bench scripts: unpack_shapes_dev NAME BUILD_DIR unpacks
# ../shared/data/research/shapes-dev.tar.xz once into BUILD_DIR/bench/shapes-dev (the .unpacked
# marker says it is complete; bench_reeb unpacks there too) and sets SHAPES_DIR and SHAPES
# (its shapes/ folder). unpack_landmarks_dev NAME BUILD_DIR does the same with landmarks-dev.tar.xz
# into BUILD_DIR/bench/landmarks-dev and sets LANDMARKS_DIR and LANDMARKS (its landmarks/ folder).
# Each returns 1, saying so, when its archive is absent (academic-use data, never in the
# repository: a fresh clone has no ../shared).

# unpack_research_archive NAME ARCHIVE_STEM DEST: ../shared/data/research/ARCHIVE_STEM.tar.xz into DEST once.
unpack_research_archive() {
  local name=$1 stem=$2 dest=$3
  local archive
  archive=$(dirname "${BASH_SOURCE[0]}")/../../shared/data/research/$stem.tar.xz
  if [ -f "$dest/.unpacked" ]; then return 0; fi
  if [ ! -f "$archive" ]; then
    echo "$name: no $archive (../shared/data absent): nothing to do" >&2
    return 1
  fi
  echo "$name: unpacking $archive into $dest" >&2
  mkdir -p "$dest"
  tar -xJf "$archive" -C "$dest"
  echo ok >"$dest/.unpacked"
}

unpack_shapes_dev() {
  SHAPES_DIR=$2/bench/shapes-dev
  SHAPES=$SHAPES_DIR/shapes
  unpack_research_archive "$1" shapes-dev "$SHAPES_DIR"
}

unpack_landmarks_dev() {
  LANDMARKS_DIR=$2/bench/landmarks-dev
  LANDMARKS=$LANDMARKS_DIR/landmarks
  unpack_research_archive "$1" landmarks-dev "$LANDMARKS_DIR"
}
