#include <gtest/gtest.h>

#include <limits>

#include "io_test_util.hpp"
#include "reebshape/io/read_mesh.hpp"

namespace reebshape::test {
namespace {

const std::vector<Vec3> square_positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.25}, {0, 1, 0}};

std::string ascii_square() {
  return "ply\nformat ascii 1.0\ncomment a square\nobj_info whatever\nelement vertex 4\nproperty float x\n"
         "property float y\nproperty float z\nelement face 2\nproperty list uchar int "
         "vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n1 1 0.25\n0 1 0\n3 0 1 2\n3 0 2 3\n";
}

TEST(PlyReader, Ascii) {
  MeshFormat format = MeshFormat::off;
  const Mesh m = parse_ply(ascii_square(), "a.ply", &format);
  EXPECT_EQ(format, MeshFormat::ply_ascii);
  EXPECT_EQ(m.positions, square_positions);
  EXPECT_EQ(m.triangles, tris({{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(m.polygon_count, 2u);
}

TEST(PlyReader, AsciiWithExtraPropertiesElementsAndPolygons) {
  const std::string text =
      "ply\r\nformat ascii 1.0\r\nelement material 1\r\nproperty list uchar float coeffs\r\nproperty uchar "
      "id\r\n"
      "element vertex 4\r\nproperty uchar red\r\nproperty double z\r\nproperty list int int neighbours\r\n"
      "property double y\r\nproperty float nx\r\nproperty double x\r\nelement face 1\r\nproperty uchar "
      "flags\r\n"
      "property list ushort uint vertex_index\r\nproperty float quality\r\nelement edge 1\r\nproperty int "
      "v1\r\n"
      "property int v2\r\nend_header\r\n"
      "3 0.5 1.5 2.5 7\r\n"
      "255 0 2 1 2 0 0.5 0\r\n1 0 0 0 0.5 1\r\n2 0.25 1 3 1 0.5 1\r\n3 0 0 1 0.5 0\r\n"
      "9 4 0 1 2 3 0.75\r\n0 1\r\n";
  const Mesh m = parse_ply(text, "x.ply");
  EXPECT_EQ(m.positions, square_positions);
  EXPECT_EQ(m.triangles, tris({{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(m.triangle_polygon, (std::vector<std::uint32_t>{0, 0}));
  EXPECT_EQ(m.polygon_count, 1u);
}

// A binary PLY of the square with the given property types.
template <class C, class I, class X>
std::string binary_square(bool big, const char* count_type, const char* index_type, const char* coord_type,
                          bool extras) {
  Bytes b(big);
  b.text("ply\nformat ");
  b.text(big ? "binary_big_endian" : "binary_little_endian");
  b.text(" 1.0\nelement vertex 4\n");
  if (extras) b.text("property uchar red\n");
  b.text(std::string("property ") + coord_type + " x\nproperty " + coord_type + " y\n");
  if (extras) b.text("property list uchar short whatever\n");
  b.text(std::string("property ") + coord_type + " z\n");
  if (extras) b.text("property double value\n");
  b.text("element face 2\n");
  if (extras) b.text("property int flags\n");
  b.text(std::string("property list ") + count_type + " " + index_type + " vertex_indices\n");
  if (extras) b.text("property uchar red\nproperty uchar green\nproperty uchar blue\n");
  if (extras) b.text("element edge 1\nproperty list uchar int ends\n");
  b.text("end_header\n");
  for (const Vec3& p : square_positions) {
    if (extras) b.put<std::uint8_t>(200);
    b.put(static_cast<X>(p.x)).put(static_cast<X>(p.y));
    if (extras) b.put<std::uint8_t>(2).put<std::int16_t>(-7).put<std::int16_t>(300);
    b.put(static_cast<X>(p.z));
    if (extras) b.put<double>(3.5);
  }
  const int faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& f : faces) {
    if (extras) b.put<std::int32_t>(-1);
    b.put(static_cast<C>(3));
    for (int v : f) b.put(static_cast<I>(v));
    if (extras) b.put<std::uint8_t>(1).put<std::uint8_t>(2).put<std::uint8_t>(3);
  }
  if (extras) b.put<std::uint8_t>(2).put<std::int32_t>(0).put<std::int32_t>(1);
  return b.str();
}

// The square as type X holds it (through volatile: GCC 12.2's SLP vectorizer may drop an inline
// double -> float -> double round trip).
template <class X>
std::vector<Vec3> square_as() {
  std::vector<Vec3> out;
  for (const Vec3& p : square_positions) {
    volatile X x = static_cast<X>(p.x), y = static_cast<X>(p.y), z = static_cast<X>(p.z);
    out.push_back({static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)});
  }
  return out;
}

template <class C, class I, class X>
void check_binary(const char* count_type, const char* index_type, const char* coord_type) {
  for (const bool big : {false, true}) {
    for (const bool extras : {false, true}) {
      SCOPED_TRACE(std::string(big ? "big" : "little") + " endian, " + count_type + " " + index_type + " " +
                   coord_type + (extras ? " with extra properties" : ""));
      MeshFormat format = MeshFormat::off;
      const Mesh m = parse_ply(binary_square<C, I, X>(big, count_type, index_type, coord_type, extras),
                               "b.ply", &format);
      EXPECT_EQ(format, big ? MeshFormat::ply_binary_big_endian : MeshFormat::ply_binary_little_endian);
      EXPECT_EQ(m.positions, square_as<X>());
      EXPECT_EQ(m.triangles, tris({{0, 1, 2}, {0, 2, 3}}));
    }
  }
}

TEST(PlyReader, BinaryFloatAndDoubleCoordinates) {
  check_binary<std::uint8_t, std::int32_t, float>("uchar", "int", "float");
  check_binary<std::uint8_t, std::int32_t, double>("uchar", "int", "double");
  check_binary<std::uint8_t, std::uint32_t, float>("uint8", "uint32", "float32");
  check_binary<std::uint8_t, std::int32_t, double>("uint8", "int32", "float64");
}

TEST(PlyReader, BinaryCountAndIndexTypes) {
  check_binary<std::int8_t, std::int8_t, float>("char", "char", "float");
  check_binary<std::uint8_t, std::uint8_t, float>("uchar", "uchar", "float");
  check_binary<std::int16_t, std::int16_t, float>("short", "short", "float");
  check_binary<std::uint16_t, std::uint16_t, float>("ushort", "ushort", "float");
  check_binary<std::int32_t, std::int32_t, float>("int", "int", "float");
  check_binary<std::uint32_t, std::uint32_t, float>("uint", "uint", "float");
  check_binary<std::int8_t, std::uint16_t, double>("int8", "uint16", "double");
  check_binary<std::uint16_t, std::int16_t, float>("uint16", "int16", "float");
  check_binary<std::int32_t, std::uint8_t, float>("int32", "uint8", "float");
  check_binary<std::uint8_t, float, float>("uchar", "float", "float");
  check_binary<std::uint8_t, double, float>("uchar", "float64", "float");
}

TEST(PlyReader, IntegerCoordinates) {
  check_binary<std::uint8_t, std::int32_t, std::int16_t>("uchar", "int", "short");
}

TEST(PlyReader, ExactDoubles) {
  Bytes b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n");
  const double values[9] = {0.1, 1.0 / 3, -1e-300, 1e300, 2.5, -0.0, 123456.789, 5e-324, 7};
  for (double v : values) b.put(v);
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  const Mesh m = parse_ply(b.str(), "d.ply");
  EXPECT_EQ(m.positions[0], (Vec3{0.1, 1.0 / 3, -1e-300}));
  EXPECT_EQ(m.positions[2], (Vec3{123456.789, 5e-324, 7}));
}

TEST(PlyReader, TriangleStrips) {
  // As igea.ply: a tristrips element instead of faces; -1 restarts the strip.
  Bytes b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n");
  for (int i = 0; i < 6; ++i) b.put(static_cast<float>(i)).put(static_cast<float>(i % 2)).put(0.0f);
  b.put<std::int32_t>(8);
  for (int v : {0, 1, 2, 3, -1, 3, 4, 5}) b.put<std::int32_t>(v);
  const Mesh m = parse_ply(b.str(), "s.ply");
  EXPECT_EQ(m.triangles, tris({{0, 1, 2}, {2, 1, 3}, {3, 4, 5}}));
  // Same in ascii, with a degenerate stitch triangle dropped.
  const Mesh a = parse_ply(
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n1 1 0\n2 0 0\n3 1 0\n4 "
      "0 0\n5 1 0\n"
      "10 0 1 2 3 3 3 -1 3 4 5\n",
      "s.ply");
  EXPECT_EQ(a.triangles, tris({{0, 1, 2}, {2, 1, 3}, {3, 4, 5}}));
}

TEST(PlyReader, PointCloudHasNoFaces) {
  const Mesh m = parse_ply(
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float "
      "z\nend_header\n"
      "0 0 0\n1 1 1\n",
      "pc.ply");
  EXPECT_EQ(m.vertex_count(), 2u);
  EXPECT_EQ(m.face_count(), 0u);
}

TEST(PlyReader, ReadMeshReportsTheEncoding) {
  TempDir dir;
  write_file(dir / "a.ply", ascii_square());
  write_file(dir / "b.ply",
             binary_square<std::uint8_t, std::int32_t, float>(true, "uchar", "int", "float", false));
  EXPECT_EQ(read_mesh(dir / "a.ply").format, MeshFormat::ply_ascii);
  EXPECT_EQ(read_mesh(dir / "b.ply").format, MeshFormat::ply_binary_big_endian);
  EXPECT_EQ(format_name(MeshFormat::ply_binary_big_endian), "ply-binary-be");
  EXPECT_EQ(format_name(MeshFormat::ply_binary_little_endian), "ply-binary-le");
}

// ---- malformed input ---------------------------------------------------------------------

const std::string header_le =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
    "float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::string le_triangle(std::int32_t c, float nan_at = 0) {
  Bytes b;
  b.text(header_le);
  b.put(0.0f).put(0.0f).put(nan_at).put(1.0f).put(0.0f).put(0.0f).put(0.0f).put(1.0f).put(0.0f);
  b.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(c);
  return b.str();
}

TEST(PlyBadInput, HeaderErrors) {
  expect_input_error([] { parse_ply("", "e.ply"); }, {"e.ply:1:", "not a PLY file"});
  expect_input_error([] { parse_ply("plyx\n", "e.ply"); }, {"e.ply:1:", "not a PLY file"});
  expect_input_error([] { parse_ply("ply\nformat ascii 1.0\nelement vertex 0\n", "h.ply"); },
                     {"h.ply:3:", "no end_header"});
  expect_input_error([] { parse_ply("ply\nformat ascii 2.0\nend_header\n", "h.ply"); },
                     {"h.ply:2:", "version"});
  expect_input_error([] { parse_ply("ply\nformat binary 1.0\nend_header\n", "h.ply"); },
                     {"h.ply:2:", "'binary'"});
  expect_input_error([] { parse_ply("ply\nelement vertex 0\nend_header\n", "h.ply"); },
                     {"h.ply:3:", "no format"});
  expect_input_error([] { parse_ply("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "h.ply"); },
                     {"h.ply:3:", "before the first element"});
  expect_input_error(
      [] { parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n", "h.ply"); },
      {"h.ply:4:", "'flaot'"});
  expect_input_error(
      [] {
        parse_ply(
            "ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n",
            "h.ply");
      },
      {"h.ply:4:", "not an integer type"});
  expect_input_error([] { parse_ply("ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "h.ply"); },
                     {"h.ply:3:", "negative"});
  expect_input_error([] { parse_ply("ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n", "h.ply"); },
                     {"h.ply:3:", "'elemnt'"});
  expect_input_error([] { parse_ply("ply\nformat ascii 1.0\nend_header\n", "h.ply"); },
                     {"h.ply:3:", "no 'vertex'"});
  expect_input_error(
      [] {
        parse_ply(
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
            "h.ply");
      },
      {"h.ply:3:", "no property 'z'"});
  expect_input_error(
      [] {
        parse_ply(
            "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 0\nproperty list uchar int corners\nend_header\n",
            "h.ply");
      },
      {"h.ply:7:", "no 'vertex_indices'"});
}

TEST(PlyBadInput, DeclaredCountsThatWouldExhaustMemory) {
  std::string text = header_le;
  text.replace(text.find("vertex 3"), 8, "vertex 4000000000");
  expect_input_error([&] { parse_ply(text + "junk", "huge.ply"); },
                     {"huge.ply:3:", "4000000000 rows", "12 bytes"});
  expect_input_error(
      [] {
        parse_ply(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 99999999\nproperty list uchar int vertex_indices\nend_header\n0.0 0.0 0.0\n1.0 0.0 "
            "0.0\n0.0 1.0 0.0\n",
            "huge.ply");
      },
      {"huge.ply:7:", "element 'face' declares 99999999 rows"});
  expect_input_error(
      [] {
        parse_ply(
            "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n",
            "huge.ply");
      },
      {"huge.ply:3:", "more than the 2^32 - 1"});
}

TEST(PlyBadInput, BinaryTruncated) {
  const std::string full = le_triangle(2);
  const std::size_t data = header_le.size();
  // Caught by the header check: 3 rows of 12 bytes cannot fit.
  expect_input_error([&] { parse_ply(full.substr(0, data + 20), "t.ply"); },
                     {"t.ply:3:", "element 'vertex' declares 3 rows but only 20 bytes"});
  expect_input_error(
      [&] { parse_ply(full.substr(0, full.size() - 2), "t.ply"); },
      {"t.ply: byte " + std::to_string(data + 36) + ":", "face 0 has 3 vertices but the file ends"});
  expect_input_error([&] { parse_ply(full.substr(0, data + 36), "t.ply"); },
                     {"t.ply:7:", "element 'face' declares 1 rows but only 0 bytes"});
}

TEST(PlyBadInput, BinaryIndexErrors) {
  const std::size_t third_index = header_le.size() + 36 + 1 + 8;
  expect_input_error([] { parse_ply(le_triangle(3), "r.ply"); },
                     {"r.ply: byte " + std::to_string(third_index) + ":",
                      "face 0 has vertex index 3 but there are only 3 vertices"});
  expect_input_error(
      [] { parse_ply(le_triangle(-2), "r.ply"); },
      {"r.ply: byte " + std::to_string(third_index) + ":", "face 0 has negative vertex index -2"});
  std::string two = le_triangle(2);
  two[header_le.size() + 36] = 2;
  expect_input_error([&] { parse_ply(two, "c.ply"); },
                     {"c.ply: byte " + std::to_string(header_le.size() + 36), "face 0 has 2 vertices"});
}

TEST(PlyBadInput, BinaryNonFinite) {
  expect_input_error([] { parse_ply(le_triangle(2, std::numeric_limits<float>::quiet_NaN()), "n.ply"); },
                     {"n.ply: byte " + std::to_string(header_le.size()) + ":", "vertex 0 has a non-finite"});
  expect_input_error([] { parse_ply(le_triangle(2, std::numeric_limits<float>::infinity()), "n.ply"); },
                     {"n.ply: byte", "non-finite"});
}

TEST(PlyBadInput, BinaryTrailingData) {
  expect_input_error(
      [] { parse_ply(le_triangle(2) + "xyz", "x.ply"); },
      {"x.ply: byte " + std::to_string(le_triangle(2).size()) + ":", "3 bytes of unexpected data"});
  EXPECT_NO_THROW(parse_ply(le_triangle(2) + "\n", "nl.ply"));
}

TEST(PlyBadInput, GenericBinaryPathErrors) {
  // A face element with an extra property takes the generic path.
  Bytes b(true);
  b.text(
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list short float vertex_indices\nproperty uchar "
      "q\nend_header\n");
  const std::size_t data = b.str().size();
  for (int i = 0; i < 9; ++i) b.put(static_cast<double>(i % 2));
  b.put<std::int16_t>(3).put(0.0f).put(1.5f).put(2.0f).put<std::uint8_t>(0);
  expect_input_error(
      [&] { parse_ply(b.str(), "g.ply"); },
      {"g.ply: byte " + std::to_string(data + 72 + 2 + 4) + ":", "vertex index 1.5, not an integer"});
  Bytes neg;
  neg.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list int int vertex_indices\nproperty uchar "
      "q\nend_header\n");
  for (int i = 0; i < 9; ++i) neg.put(0.0);
  neg.put<std::int32_t>(-5).put<std::uint8_t>(0);
  expect_input_error([&] { parse_ply(neg.str(), "n.ply"); }, {"n.ply: byte", "negative list length -5"});
  Bytes big;
  big.text(neg.str().substr(0, neg.str().size() - 5));
  big.put<std::int32_t>(2000000000).put<std::int32_t>(0);
  expect_input_error([&] { parse_ply(big.str(), "l.ply"); },
                     {"l.ply: byte", "list of 2000000000 values but the file ends"});
}

TEST(PlyBadInput, AsciiErrors) {
  const std::string h =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "a.ply"); },
                     {"a.ply:13:", "face 0 has vertex index 3 but there are only 3 vertices"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "a.ply"); },
                     {"a.ply:13:", "negative vertex index -1"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "a.ply"); }, {"a.ply:11:", "'x'"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n", "a.ply"); },
                     {"a.ply:11:", "vertex 1", "before property 'z'"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 0 0 5\n0 1 0\n3 0 1 2\n", "a.ply"); },
                     {"a.ply:11:", "more values than the 3 properties"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "a.ply"); },
                     {"a.ply:13:", "declares 3 vertices but the line ends after 2"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "a.ply"); },
                     {"a.ply:13:", "face 0 has 2 vertices"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "a.ply"); },
                     {"a.ply:11:", "non-finite"});
  expect_input_error([&] { parse_ply(h + "0.000 0.000 0.000\n1.000 0.000 0.000\n", "a.ply"); },
                     {"a.ply:11:", "file ends after 2 of the 3 'vertex' rows"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 0 0\n", "a.ply"); }, {"a.ply:3:", "declares 3 rows"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", "a.ply"); },
                     {"a.ply:14:", "after the last element"});
  expect_input_error([&] { parse_ply(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n", "a.ply"); },
                     {"a.ply:13:", "'2.5'"});
}

TEST(PlyBadInput, BinaryGarbage) {
  std::string garbage = header_le;
  for (int i = 0; i < 40; ++i) garbage += static_cast<char>(0xff);
  expect_input_error([&] { parse_ply(garbage, "g.ply"); }, {"g.ply: byte"});
}

}  // namespace
}  // namespace reebshape::test
