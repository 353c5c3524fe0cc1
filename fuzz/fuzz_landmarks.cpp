// libFuzzer target: the landmark readers (.vts lines, kinds.csv) and the check of .vts positions
// against a small mesh.
#include "fuzz_common.hpp"
#include "reebshape/io/landmark_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using reebshape::InputError;
  if (size == 0) return 0;
  // The first byte picks the parser.
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string name = "fuzz.txt";
  try {
    if (data[0] % 2 == 0) {
      const std::vector<reebshape::VtsLandmark> l = reebshape::parse_vts(bytes, name);
      if (l.empty()) reebshape::fuzz::bug("no landmark and no error");
      for (std::size_t i = 1; i < l.size(); ++i)
        if (l[i].line <= l[i - 1].line) reebshape::fuzz::bug("lines out of order");
      reebshape::Mesh mesh;
      mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
      mesh.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
      if (reebshape::landmark_positions(l, mesh, name).size() != l.size()) reebshape::fuzz::bug("position count");
    } else {
      for (const reebshape::LandmarkKindRow& k : reebshape::parse_landmark_kinds(bytes, name))
        if (k.class_name.empty() || k.line < 2) reebshape::fuzz::bug("bad row");
    }
  } catch (const InputError& e) {
    reebshape::fuzz::check_message(e, name);
  }
  return 0;
}
