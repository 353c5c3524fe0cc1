#include <gtest/gtest.h>

#include <chrono>

#include "io_test_util.hpp"
#include "reebshape/io/read_mesh.hpp"

namespace reebshape::test {
namespace {

constexpr std::string_view square = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

TEST(OffReader, ReadsTriangles) {
  const Mesh m = parse_off(square, "sq.off");
  ASSERT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(m.positions[2], (Vec3{1, 1, 0}));
  EXPECT_EQ(m.triangles, tris({{0, 1, 2}, {0, 2, 3}}));
  EXPECT_TRUE(m.triangle_polygon.empty());
  EXPECT_EQ(m.polygon_count, 2u);
}

TEST(OffReader, CountsOnTheHeaderLineCommentsBlankLinesAndCrlf) {
  const Mesh m = parse_off(
      "# leading comment\r\n\r\nOFF 4 2 0 # counts here\r\n# between\r\n0 0 0\r\n1 0 0 # trailing\r\n\r\n1 1 "
      "0\r\n0 1 "
      "0\r\n3 0 1 2\r\n   3 0 2 3   \r\n# end\r\n",
      "c.off");
  expect_same_mesh(m, parse_off(square, "sq.off"));
}

TEST(OffReader, NoKeywordAndNoEdgeCount) {
  const Mesh m = parse_off("4 2\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n", "nokw.off");
  expect_same_mesh(m, parse_off(square, "sq.off"));
}

TEST(OffReader, ExactDecimalParsing) {
  const Mesh m = parse_off("OFF\n3 1 0\n0.1 0.3 -1e-300\n+2.5 1e300 .5\n3. 0 7\n3 0 1 2\n", "x.off");
  EXPECT_EQ(m.positions[0], (Vec3{0.1, 0.3, -1e-300}));
  EXPECT_EQ(m.positions[1], (Vec3{2.5, 1e300, 0.5}));
  EXPECT_EQ(m.positions[2], (Vec3{3, 0, 7}));
}

TEST(OffReader, SkipsColourNormalAndTextureColumns) {
  const Mesh expected = parse_off(square, "sq.off");
  // COFF: RGBA per vertex; face colours after the indices.
  expect_same_mesh(
      parse_off("COFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 1 1 1 "
                "1\n3 0 1 2 255 0 0\n3 0 2 3 0.5 0.5 0.5 1\n",
                "c.off"),
      expected);
  expect_same_mesh(
      parse_off("NOFF\n4 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n3 0 2 3\n",
                "n.off"),
      expected);
  expect_same_mesh(
      parse_off("CNOFF\n4 2 0\n0 0 0 0 0 1 1 0 0 1\n1 0 0 0 0 1 1 0 0 1\n1 1 0 0 0 1 1 0 0 1\n0 1 0 0 0 1 1 "
                "0 0 1\n3 0 1 2\n3 0 2 3\n",
                "cn.off"),
      expected);
  expect_same_mesh(
      parse_off("STOFF\n4 2 0\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n3 0 1 2\n3 0 2 3\n", "st.off"),
      expected);
  expect_same_mesh(
      parse_off("STCNOFF\n4 2 0\n0 0 0 0 0 1 0.5 0.5 0.5 1 0 0\n1 0 0 0 0 1 0.5 0.5 0.5 1 1 0\n1 1 0 0 0 1 "
                "0.5 0.5 0.5 1 1 1\n0 1 0 0 0 1 0.5 0.5 0.5 1 0 1\n3 0 1 2\n3 0 2 3\n",
                "stcn.off"),
      expected);
}

TEST(OffReader, HomogeneousAndDimensionHeaders) {
  const Mesh expected = parse_off(square, "sq.off");
  expect_same_mesh(
      parse_off("4OFF\n4 2 0\n0 0 0 2\n2 0 0 2\n3 3 0 3\n0 0.5 0 0.5\n3 0 1 2\n3 0 2 3\n", "h.off"),
      expected);
  expect_same_mesh(parse_off("nOFF\n3\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n", "d.off"),
                   expected);
}

TEST(OffReader, TriangulatesPolygonsAndKeepsTheMap) {
  const Mesh m = parse_off(
      "OFF\n6 3 0\n0 0 0\n1 0 0\n2 0 0\n2 1 0\n1 1 0\n0 1 0\n3 0 1 4\n4 1 2 3 4\n5 0 1 2 3 5\n", "p.off");
  EXPECT_EQ(m.triangles, tris({{0, 1, 4}, {1, 2, 3}, {1, 3, 4}, {0, 1, 2}, {0, 2, 3}, {0, 3, 5}}));
  EXPECT_EQ(m.triangle_polygon, (std::vector<std::uint32_t>{0, 1, 1, 2, 2, 2}));
  EXPECT_EQ(m.polygon_count, 3u);
}

TEST(OffReader, FaceIndicesMayContinueOnTheNextLines) {
  // As libigl's inspired_mesh_quads_*.off: every index on a line of its own, blank lines between faces.
  const Mesh m = parse_off("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 \n1 \n2 \n3 \n\n", "q.off");
  EXPECT_EQ(m.triangles, tris({{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(m.polygon_count, 1u);
}

TEST(OffReader, EmptyMeshIsFine) {
  const Mesh m = parse_off("OFF\n0 0 0\n", "e.off");
  EXPECT_EQ(m.vertex_count(), 0u);
  EXPECT_EQ(m.face_count(), 0u);
}

TEST(OffReader, ReadMeshChoosesTheReaderByExtension) {
  TempDir dir;
  write_file(dir / "sq.OFF", square);
  const LoadedMesh loaded = read_mesh(dir / "sq.OFF");
  EXPECT_EQ(loaded.format, MeshFormat::off);
  EXPECT_FALSE(loaded.gzip);
  EXPECT_EQ(format_name(loaded.format), "off");
  EXPECT_EQ(loaded.mesh.face_count(), 2u);
}

TEST(OffReader, LargeFileIsFast) {
  // 250k vertices, ~500k faces; the 1M-face timing is in the report, this guards against regressions.
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) about "literal" + std::string.
  std::string text = "OFF\n";
  const auto put = [&text](auto... parts) { ((text += parts), ...); };
  const int n = 500;
  put(std::to_string(n * n), " ", std::to_string(2 * (n - 1) * (n - 1)), " 0\n");
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) put(std::to_string(i * 0.001), " ", std::to_string(j * 0.001), " 0.5\n");
  }
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j;
      put("3 ", std::to_string(a), " ", std::to_string(a + 1), " ", std::to_string(a + n + 1), "\n");
      put("3 ", std::to_string(a), " ", std::to_string(a + n + 1), " ", std::to_string(a + n), "\n");
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Mesh m = parse_off(text, "big.off");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(m.face_count(), static_cast<std::size_t>(2 * (n - 1) * (n - 1)));
  EXPECT_LT(seconds, 1.0);  // generous: shared machines and sanitizer builds
}

// ---- malformed input ---------------------------------------------------------------------

TEST(OffBadInput, Empty) {
  expect_input_error([] { parse_off("", "e.off"); }, {"e.off:1:", "empty"});
  expect_input_error([] { parse_off("# only a comment\n\n", "c.off"); }, {"c.off:", "empty"});
}

TEST(OffBadInput, WrongKeyword) {
  expect_input_error([] { parse_off("PLY\n3 1 0\n", "k.off"); }, {"k.off:1:", "'PLY'"});
  expect_input_error([] { parse_off("XOFF\n3 1 0\n", "k.off"); }, {"k.off:1:", "'XOFF'"});
  expect_input_error([] { parse_off("OFF BINARY\n", "b.off"); }, {"b.off:1:", "binary OFF"});
  expect_input_error([] { parse_off("nOFF\n4\n3 1 0\n", "d.off"); }, {"d.off:2:", "dimension 4"});
}

TEST(OffBadInput, BadCounts) {
  expect_input_error([] { parse_off("OFF\n-3 1 0\n", "n.off"); }, {"n.off:2:", "negative"});
  expect_input_error([] { parse_off("OFF\nthree 1 0\n", "n.off"); }, {"n.off:2:", "'three'"});
  expect_input_error([] { parse_off("OFF\n99999999999999999999999 1 0\n", "o.off"); },
                     {"o.off:2:", "vertex count"});
  expect_input_error([] { parse_off("OFF\n3\n", "m.off"); }, {"m.off:2:", "face count"});
  expect_input_error([] { parse_off("OFF\n3 1 0 7\n", "x.off"); }, {"x.off:2:", "'7'"});
  expect_input_error([] { parse_off("OFF\n5000000000 1 0\n", "big.off"); },
                     {"big.off:2:", "5000000000 vertices"});
}

TEST(OffBadInput, DeclaredCountsThatWouldExhaustMemory) {
  // Must fail before reserving anything.
  expect_input_error([] { parse_off("OFF\n4000000000 4000000000 0\n0 0 0\n", "huge.off"); },
                     {"huge.off:2:", "4000000000 vertices and 4000000000 faces", "bytes"});
}

TEST(OffBadInput, TruncatedVertices) {
  // Long coordinates, so that the byte count check (tested above) passes and parsing finds the end.
  expect_input_error(
      [] {
        parse_off("OFF\n4 1 0\n0.00000000 0.00000000 0.00000000\n1.00000000 0.00000000 0.00000000\n3 0 1 2\n",
                  "t.off");
      },
      {"t.off:5:", "file ends after 3 of the 4 vertices"});
  expect_input_error([] { parse_off("OFF\n3 0 0\n0.0000 0.0000 0.0000\n1.0000 0.0000 0.0000\n", "t.off"); },
                     {"t.off:4:", "file ends after 2 of the 3 vertices"});
  expect_input_error(
      [] { parse_off("OFF\n3 0 0\n0.0000 0.0000 0.0000\n1.0000 0.0000 0.0000\n1 2", "t.off"); },
      {"t.off:5:", "file ends in vertex 2: it has 2 coordinates, expected 3"});
}

TEST(OffBadInput, TruncatedFaces) {
  const std::string v = "OFF\n3 2 0\n0.0000 0.0000 0.0000\n1.0000 0.0000 0.0000\n0.0000 1.0000 0.0000\n";
  expect_input_error([&] { parse_off(v + "3 0 1 2\n", "t.off"); },
                     {"t.off:6:", "file ends after 1 of the 2 faces"});
  expect_input_error([&] { parse_off(v + "3 0 1", "t.off"); },
                     {"t.off:6:", "file ends in face 0: it declares 3 vertices, 2 are listed"});
}

TEST(OffBadInput, MoreFacesThanDeclared) {
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", "m.off"); },
                     {"m.off:7:", "after the 1 faces"});
}

TEST(OffBadInput, IndexOutOfRange) {
  expect_input_error([] { parse_off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 57\n", "r.off"); },
                     {"r.off:7:", "face 1 has vertex index 57 but there are only 3 vertices"});
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "r.off"); },
                     {"r.off:6:", "face 0 has negative vertex index -1"});
  expect_input_error(
      [] { parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 99999999999999999999 2\n", "r.off"); },
      {"r.off:6:", "face 0", "not an integer"});
}

TEST(OffBadInput, FaceWithFewerThanThreeVertices) {
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "f.off"); },
                     {"f.off:6:", "face 0 has 2 vertices"});
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "f.off"); },
                     {"f.off:6:", "face 0 has -3 vertices"});
}

TEST(OffBadInput, NonFiniteCoordinates) {
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "nan.off"); },
                     {"nan.off:4:", "vertex 1", "non-finite"});
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "inf.off"); },
                     {"inf.off:4:", "vertex 1", "non-finite"});
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 1e999 0\n0 1 0\n3 0 1 2\n", "big.off"); },
                     {"big.off:4:", "vertex 1", "non-finite"});
}

TEST(OffBadInput, NonNumericTokens) {
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 0x 0\n0 1 0\n3 0 1 2\n", "t.off"); },
                     {"t.off:4:", "vertex 1", "'0x'"});
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 0 0 red\n0 1 0\n3 0 1 2\n", "t.off"); },
                     {"t.off:4:", "'red'"});
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", "t.off"); },
                     {"t.off:6:", "'1.5'"});
  expect_input_error([] { parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 blue\n", "t.off"); },
                     {"t.off:6:", "'blue'"});
}

TEST(OffBadInput, BinaryGarbage) {
  std::string garbage = "OFF\n3 1 0\n";
  for (int i = 0; i < 64; ++i) garbage += static_cast<char>((i * 37) & 0xff);
  expect_input_error([&] { parse_off(garbage, "g.off"); }, {"g.off:"});
  expect_input_error([] { parse_off(std::string("\x00\x01\x02\xff", 4), "z.off"); }, {"z.off:1:", "\\x00"});
}

TEST(OffBadInput, UnknownExtensionAndMissingFile) {
  TempDir dir;
  write_file(dir / "mesh.xyz", square);
  expect_input_error([&] { read_mesh(dir / "mesh.xyz"); }, {"mesh.xyz", "'.xyz'"});
  expect_input_error([&] { read_mesh(dir / "noext"); }, {"noext", "extension"});
  expect_input_error([&] { read_mesh(dir / "missing.off"); }, {"missing.off", "cannot open", "No such file"});
  fs::create_directory(dir / "folder.off");
  expect_input_error([&] { read_mesh(dir / "folder.off"); }, {"folder.off", "directory"});
}

TEST(OffBadInput, ErrorsNameTheFileGivenToReadMesh) {
  TempDir dir;
  write_file(dir / "bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
  expect_input_error([&] { read_mesh(dir / "bad.off"); },
                     {(dir / "bad.off").string() + ":6:", "vertex index 9 but there are only 3 vertices"});
}

}  // namespace
}  // namespace reebshape::test
