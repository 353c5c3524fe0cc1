#include <gtest/gtest.h>

#include <limits>

#include "io_test_util.hpp"
#include "reebshape/io/read_mesh.hpp"

namespace reebshape::test {
namespace {

using Tri = std::array<Vec3, 3>;

// Two triangles of a square sharing an edge, written as STL stores them: corners repeated.
const std::vector<Tri> square = {
    Tri{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}},
    Tri{Vec3{0, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}},
};

std::string ascii_stl(const std::vector<Tri>& tris, std::string_view solid = "solid square") {
  std::string s = std::string(solid) + "\n";
  for (const Tri& t : tris) {
    s += "  facet normal 0 0 1\n    outer loop\n";
    for (const Vec3& p : t) {
      s += "      vertex " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) +
           "\n";
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid square\n";
}

std::string binary_stl(const std::vector<Tri>& tris, std::string header = "binary") {
  header.resize(80, ' ');
  Bytes b;
  b.text(header);
  b.put(static_cast<std::uint32_t>(tris.size()));
  for (const Tri& t : tris) {
    b.put(0.0f).put(0.0f).put(1.0f);
    for (const Vec3& p : t)
      b.put(static_cast<float>(p.x)).put(static_cast<float>(p.y)).put(static_cast<float>(p.z));
    b.put<std::uint16_t>(0);
  }
  return b.str();
}

// Rounded to float as binary STL stores it. Through volatile floats: GCC 12.2 at -O2 (SLP
// vectorizer) drops the double -> float -> double round trip of an inline Vec3{(float)x, ...}.
Vec3 float_precision(const Vec3& p) {
  volatile float x = static_cast<float>(p.x), y = static_cast<float>(p.y), z = static_cast<float>(p.z);
  return {x, y, z};
}

void expect_welded_square(const Mesh& m) {
  ASSERT_EQ(m.vertex_count(), 4u);
  // First occurrence order.
  EXPECT_EQ(m.positions, (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  EXPECT_EQ(m.triangles, tris({{0, 1, 2}, {0, 2, 3}}));
}

TEST(StlReader, AsciiIsWelded) {
  MeshFormat format = MeshFormat::off;
  const Mesh m = parse_stl(ascii_stl(square), "a.stl", &format);
  EXPECT_EQ(format, MeshFormat::stl_ascii);
  expect_welded_square(m);
}

TEST(StlReader, BinaryIsWelded) {
  MeshFormat format = MeshFormat::off;
  const Mesh m = parse_stl(binary_stl(square), "b.stl", &format);
  EXPECT_EQ(format, MeshFormat::stl_binary);
  expect_welded_square(m);
}

TEST(StlReader, BinaryStartingWithSolid) {
  MeshFormat format = MeshFormat::off;
  const Mesh m = parse_stl(binary_stl(square, "solid exported by a careless tool"), "s.stl", &format);
  EXPECT_EQ(format, MeshFormat::stl_binary);
  expect_welded_square(m);
}

TEST(StlReader, NegativeZeroWeldsWithZero) {
  const std::vector<Tri> t = {Tri{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                              Tri{Vec3{-0.0, -0.0, -0.0}, Vec3{0, 1, 0}, Vec3{-1, 0, 0}}};
  const Mesh b = parse_stl(binary_stl(t), "z.stl");
  EXPECT_EQ(b.vertex_count(), 4u);
  EXPECT_EQ(b.triangles, tris({{0, 1, 2}, {0, 2, 3}}));
  const Mesh a = parse_stl(
      "solid z\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\nfacet normal 0 0 1\nouter loop\nvertex -0 -0.0 0\nvertex 0 1 0\nvertex -1 0 0\n"
      "endloop\nendfacet\nendsolid z\n",
      "z.stl");
  EXPECT_EQ(a.triangles, tris({{0, 1, 2}, {0, 2, 3}}));
}

TEST(StlReader, NearlyEqualCoordinatesAreNotWelded) {
  const Mesh m = parse_stl(
      "solid n\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1e-300\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid n\n",
      "n.stl");
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(m.triangles, tris({{0, 1, 2}, {3, 1, 2}}));
}

TEST(StlReader, UppercaseKeywordsMultipleSolidsCrlfAndNoNormal) {
  const std::string text =
      "SOLID A\r\nFACET NORMAL 0 0 1\r\nOUTER LOOP\r\nVERTEX 0 0 0\r\nVERTEX 1 0 0\r\nVERTEX 1 1 "
      "0\r\nENDLOOP\r\n"
      "ENDFACET\r\nENDSOLID A\r\nsolid b\r\nfacet\r\nouter loop\r\nvertex 0 0 0\r\nvertex 1 1 0\r\nvertex 0 "
      "1 0\r\n"
      "endloop\r\nendfacet\r\nendsolid\r\n";
  expect_welded_square(parse_stl(text, "m.stl"));
}

TEST(StlReader, ManyTrianglesWeldLikeAGrid) {
  // A 40x40 grid: 1600 vertices, 2 * 39 * 39 triangles.
  std::vector<Tri> t;
  const int n = 40;
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j + 1 < n; ++j) {
      const Vec3 a{i * 0.1, j * 0.1, 0}, b{(i + 1) * 0.1, j * 0.1, 0}, c{i * 0.1, (j + 1) * 0.1, 0},
          d{(i + 1) * 0.1, (j + 1) * 0.1, 0};
      t.push_back({a, b, d});
      t.push_back({a, d, c});
    }
  }
  const Mesh m = parse_stl(binary_stl(t), "g.stl");
  EXPECT_EQ(m.vertex_count(), static_cast<std::size_t>(n * n));
  EXPECT_EQ(m.face_count(), t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(m.positions[m.triangles[k][c]], float_precision(t[k][c]));
    }
  }
}

TEST(StlReader, ReadMesh) {
  TempDir dir;
  write_file(dir / "a.stl", ascii_stl(square));
  write_file(dir / "b.STL", binary_stl(square));
  EXPECT_EQ(read_mesh(dir / "a.stl").format, MeshFormat::stl_ascii);
  EXPECT_EQ(read_mesh(dir / "b.STL").format, MeshFormat::stl_binary);
  EXPECT_EQ(format_name(MeshFormat::stl_ascii), "stl-ascii");
  EXPECT_EQ(format_name(MeshFormat::stl_binary), "stl-binary");
}

// ---- malformed input ---------------------------------------------------------------------

TEST(StlBadInput, EmptyAndShort) {
  expect_input_error([] { parse_stl("", "e.stl"); }, {"e.stl: byte 0:", "empty"});
  expect_input_error([] { parse_stl("hello", "s.stl"); }, {"s.stl: byte 0:", "5 bytes"});
  expect_input_error([] { parse_stl("solid", "s.stl"); }, {"s.stl:1:", "without 'endsolid'"});
}

TEST(StlBadInput, BinarySizeMismatch) {
  const std::string b = binary_stl(square);
  expect_input_error([&] { parse_stl(b.substr(0, b.size() - 1), "t.stl"); },
                     {"t.stl: byte 80:", "declares 2 triangles", "184 bytes", "183 bytes"});
  expect_input_error([&] { parse_stl(b + "x", "t.stl"); }, {"t.stl: byte 80:", "185 bytes"});
  // Starts with "solid" but is a truncated binary file: the binary diagnosis, not an ascii one.
  const std::string s = binary_stl(square, "solid binary");
  expect_input_error([&] { parse_stl(s.substr(0, s.size() - 10), "s.stl"); },
                     {"s.stl: byte 80:", "declares 2 triangles"});
}

TEST(StlBadInput, BinaryNonFinite) {
  std::vector<Tri> t = square;
  t[1][2].y = std::numeric_limits<double>::quiet_NaN();
  expect_input_error(
      [&] { parse_stl(binary_stl(t), "n.stl"); },
      {"n.stl: byte " + std::to_string(84 + 50 + 12 + 24) + ":", "triangle 1 has a non-finite vertex"});
}

TEST(StlBadInput, AsciiErrors) {
  const std::string good = ascii_stl(square);
  expect_input_error([&] { parse_stl(good.substr(0, good.find("endloop")), "t.stl"); },
                     {"t.stl:", "file ends in facet 0"});
  expect_input_error([&] { parse_stl(good.substr(0, good.rfind("endsolid")), "t.stl"); },
                     {"t.stl:15:", "without 'endsolid'"});
  std::string bad = good;
  bad.replace(bad.find("vertex 1.000000"), 15, "vertex abc");
  expect_input_error([&] { parse_stl(bad, "t.stl"); }, {"t.stl:5:", "facet 0", "'abc'"});
  bad = good;
  bad.replace(bad.find("outer loop"), 10, "outer lop");
  expect_input_error([&] { parse_stl(bad, "t.stl"); }, {"t.stl:3:", "expected 'loop', found 'lop'"});
  bad = good;
  bad.replace(bad.find("vertex 1.000000"), 15, "vertex nan");
  expect_input_error([&] { parse_stl(bad, "t.stl"); }, {"t.stl:5:", "non-finite"});
  expect_input_error(
      [] {
        parse_stl(
            "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 "
            "0\nendloop\nendfacet\nendsolid\n",
            "t.stl");
      },
      {"t.stl:6:", "facet 0 has 2 vertices"});
  expect_input_error([] { parse_stl("solid x\nfacet normal 0 0\nouter loop\n", "t.stl"); },
                     {"t.stl:2:", "normal has 2 components"});
  expect_input_error([] { parse_stl("solid x\nendsolid x\ngarbage\n", "t.stl"); }, {"t.stl:3:", "'garbage'"});
}

}  // namespace
}  // namespace reebshape::test
