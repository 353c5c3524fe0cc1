// libFuzzer target: parse_ply on arbitrary bytes.
#include "fuzz_common.hpp"
#include "reebshape/io/read_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  reebshape::fuzz::run(data, size, "fuzz.ply", [](std::string_view b, const std::string& n) {
    reebshape::MeshFormat format = reebshape::MeshFormat::off;
    return reebshape::parse_ply(b, n, &format);
  });
  return 0;
}
