#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/gzip.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/write_mesh.hpp"

namespace reebshape::test {
namespace {

Mesh small_mesh() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5}, {0, 1, 0.25}};
  const std::uint32_t quad[4] = {0, 1, 2, 3};
  add_polygon(m, quad, 4);
  const std::uint32_t tri[3] = {0, 2, 1};
  add_polygon(m, tri, 3);
  return m;
}

TEST(Gzip, RoundTripAndMultipleMembers) {
  const std::string text(100000, 'x');
  EXPECT_EQ(gunzip(gzip(text), "t.gz"), text);
  EXPECT_EQ(gunzip(gzip("abc") + gzip("") + gzip("def"), "cat.gz"), "abcdef");
  EXPECT_EQ(gunzip(gzip("abc") + std::string(16, '\0'), "pad.gz"), "abc");
  EXPECT_EQ(gunzip(gzip(""), "e.gz"), "");
}

TEST(Gzip, EveryFormatReadsTransparently) {
  TempDir dir;
  const Mesh m = small_mesh();
  const std::pair<std::string, std::string> files[] = {
      {"m.off", encode_off(m)},
      {"m.obj", encode_obj(m)},
      {"m.ply", encode_ply(m)},
      {"m.stl",
       "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0.5\nendloop\n"
       "endfacet\nendsolid s\n"}};
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    write_file(dir / name, bytes);
    write_file(dir / (name + ".gz"), gzip(bytes));
    const LoadedMesh plain = read_mesh(dir / name);
    const LoadedMesh packed = read_mesh(dir / (name + ".gz"));
    EXPECT_FALSE(plain.gzip);
    EXPECT_TRUE(packed.gzip);
    EXPECT_EQ(plain.format, packed.format);
    expect_same_mesh(plain.mesh, packed.mesh);
    EXPECT_EQ(read_file_bytes(dir / (name + ".gz")), bytes);
  }
  // Binary STL too, and an upper-case extension.
  std::string stl(80, ' ');
  stl += std::string("\x01\x00\x00\x00", 4);
  stl += std::string(50, '\0');
  write_file(dir / "b.STL.GZ", gzip(stl));
  EXPECT_EQ(read_mesh(dir / "b.STL.GZ").format, MeshFormat::stl_binary);
}

TEST(Gzip, ConcatenatedMembersFormOneFile) {
  TempDir dir;
  const std::string off = encode_off(small_mesh());
  const std::size_t half = off.size() / 2;
  write_file(dir / "two.off.gz", gzip(off.substr(0, half)) + gzip(off.substr(half)));
  expect_same_mesh(read_mesh(dir / "two.off.gz").mesh, small_mesh());
}

TEST(Gzip, ErrorsInsideGzippedFilesNameTheFile) {
  TempDir dir;
  write_file(dir / "bad.off.gz", gzip("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"));
  expect_input_error([&] { read_mesh(dir / "bad.off.gz"); }, {"bad.off.gz:6:", "vertex index 3"});
}

TEST(GzipBadInput, NotGzipCorruptTruncated) {
  expect_input_error([] { gunzip("", "e.gz"); }, {"e.gz: byte 0:", "empty"});
  expect_input_error([] { gunzip("OFF\n", "p.gz"); }, {"p.gz: byte 0:", "not gzip"});
  const std::string good = gzip(std::string(5000, 'a') + "bcdefgh");
  expect_input_error([&] { gunzip(good.substr(0, good.size() - 6), "t.gz"); }, {"t.gz: byte", "truncated"});
  expect_input_error([&] { gunzip(good.substr(0, 12), "t.gz"); }, {"t.gz: byte", "truncated"});
  std::string corrupt = good;
  corrupt[corrupt.size() - 3] ^= 0x55;  // in the length trailer
  expect_input_error([&] { gunzip(corrupt, "c.gz"); }, {"c.gz: byte", "corrupt"});
  corrupt = good;
  corrupt[12] = static_cast<char>(0xff);  // in the deflate data
  expect_input_error([&] { gunzip(corrupt, "c.gz"); }, {"c.gz: byte", "corrupt"});
  expect_input_error([&] { gunzip(good + "trailing", "x.gz"); },
                     {"x.gz: byte " + std::to_string(good.size()) + ":", "after the end of the gzip stream"});
  TempDir dir;
  write_file(dir / "plain.off.gz", "OFF\n0 0 0\n");
  expect_input_error([&] { read_mesh(dir / "plain.off.gz"); }, {"plain.off.gz: byte 0:", "not gzip"});
}

}  // namespace
}  // namespace reebshape::test
