// Landmark files (landmark_files.hpp): .vts lines "vertex x y z" or "vertex", the check of the
// positions against the mesh, kinds.csv; a one-line "file:line: what" for every malformed input.
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "reebshape/io/landmark_files.hpp"
#include "reebshape/mesh/generators.hpp"

namespace reebshape::test {
namespace {

TEST(VtsFile, ReadsIdsAndPositions) {
  const std::vector<VtsLandmark> l =
      parse_vts("  1836     0.172326     0.114202      -0.9722\r\n7\n0 1 2 3\n\n\n", "a.vts");
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].vertex, 1836u);
  EXPECT_TRUE(l[0].has_position);
  EXPECT_DOUBLE_EQ(l[0].position.x, 0.172326);
  EXPECT_DOUBLE_EQ(l[0].position.z, -0.9722);
  EXPECT_EQ(l[0].line, 1u);
  EXPECT_EQ(l[1].vertex, 7u);
  EXPECT_FALSE(l[1].has_position);
  EXPECT_EQ(l[2].line, 3u);
  EXPECT_EQ(l[2].position, (Vec3{1, 2, 3}));
  // No final newline.
  EXPECT_EQ(parse_vts("5 0 0 0", "b.vts").size(), 1u);
}

TEST(VtsFile, RefusesMalformedLines) {
  expect_input_error([] { parse_vts("1 0 0 0\nx 0 0 0\n", "a.vts"); }, {"a.vts:2:", "'x'", "not an integer"});
  expect_input_error([] { parse_vts("-1 0 0 0\n", "a.vts"); }, {"a.vts:1:", "-1", "out of range"});
  expect_input_error([] { parse_vts("4294967295\n", "a.vts"); }, {"a.vts:1:", "out of range"});
  expect_input_error([] { parse_vts("1.5 0 0 0\n", "a.vts"); }, {"a.vts:1:", "not an integer"});
  expect_input_error([] { parse_vts("1 0 0\n", "a.vts"); }, {"a.vts:1:", "2 of the 3 coordinates"});
  expect_input_error([] { parse_vts("1 0 0 0 9\n", "a.vts"); }, {"a.vts:1:", "'9'", "4 numbers"});
  expect_input_error([] { parse_vts("1 0 nan 0\n", "a.vts"); }, {"a.vts:1:", "not finite"});
  expect_input_error([] { parse_vts("1 0 zero 0\n", "a.vts"); }, {"a.vts:1:", "'zero'", "not a number"});
  // An empty line before the last landmark would renumber the landmarks after it.
  expect_input_error([] { parse_vts("1 0 0 0\n2 0 0 0\n\n3 0 0 0\n", "a.vts"); },
                     {"a.vts:3:", "empty line before the last landmark"});
  expect_input_error([] { parse_vts("", "a.vts"); }, {"a.vts:", "no landmarks"});
  expect_input_error([] { parse_vts(" \n\n", "a.vts"); }, {"a.vts:", "no landmarks"});
  expect_input_error([] { read_vts("/nonexistent/reebshape/a.vts"); }, {"/nonexistent/reebshape/a.vts"});
}

TEST(VtsFile, PositionsMustBeTheMeshs) {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  const std::vector<Vec3> p =
      landmark_positions(parse_vts("2 0 1 0\n3\n1 1.000001 0 0\n", "a.vts"), mesh, "a.vts");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], (Vec3{0, 1, 0}));
  EXPECT_EQ(p[1], (Vec3{0, 0, 1}));  // no position given: not checked
  EXPECT_EQ(p[2], (Vec3{1, 0, 0}));  // within the tolerance (1e-5 of the diagonal)
  expect_input_error([&] { landmark_positions(parse_vts("0 0 0 0\n4 0 0 0\n", "a.vts"), mesh, "a.vts"); },
                     {"a.vts:2:", "vertex 4 is out of range", "4 vertices"});
  expect_input_error([&] { landmark_positions(parse_vts("0 0 0 0\n1 0 1 0\n", "a.vts"), mesh, "a.vts"); },
                     {"a.vts:2:", "vertex 1 is at (1 0 0) in the mesh, not at (0 1 0)"});
}

TEST(KindsCsv, ReadsRows) {
  const std::string text =
      "class_index,class_name,landmark,kind,description\n"
      "1,Human,0,tip,toe in right leg (\"right\" is to the human himself, not to the viewer)\n"
      "# a comment\n"
      "1,Human,4,joint,knee in right leg\n"
      "20,Fourleg,2,joint,\n";
  const std::vector<LandmarkKindRow> k = parse_landmark_kinds(text, "kinds.csv");
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[0].class_index, 1u);
  EXPECT_EQ(k[0].class_name, "Human");
  EXPECT_EQ(k[0].landmark, 0u);
  EXPECT_EQ(k[0].kind, LandmarkKind::tip);
  EXPECT_EQ(k[0].description, "toe in right leg (\"right\" is to the human himself, not to the viewer)");
  EXPECT_EQ(k[1].kind, LandmarkKind::joint);
  EXPECT_EQ(k[1].line, 4u);
  EXPECT_EQ(k[2].class_name, "Fourleg");
  EXPECT_EQ(k[2].description, "");
  // Columns in another order.
  const auto r =
      parse_landmark_kinds("kind,landmark,class_name,description,class_index\njoint,3,Hand,x,10\n", "k.csv");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].landmark, 3u);
  EXPECT_EQ(r[0].class_index, 10u);
  EXPECT_EQ(r[0].kind, LandmarkKind::joint);
}

TEST(KindsCsv, RefusesMalformedRows) {
  const std::string header = "class_index,class_name,landmark,kind,description\n";
  expect_input_error([&] { parse_landmark_kinds("class_index,class_name,landmark,description\n", "k.csv"); },
                     {"k.csv:1:", "no column named kind"});
  expect_input_error([&] { parse_landmark_kinds("", "k.csv"); }, {"k.csv:", "empty"});
  expect_input_error([&] { parse_landmark_kinds(header + "1,Human,0,tip\n", "k.csv"); },
                     {"k.csv:2:", "4 cells"});
  expect_input_error([&] { parse_landmark_kinds(header + "1,Human,0,end,x\n", "k.csv"); },
                     {"k.csv:2:", "'end'", "tip or joint"});
  expect_input_error([&] { parse_landmark_kinds(header + "1,Human,-3,tip,x\n", "k.csv"); },
                     {"k.csv:2:", "landmark '-3'"});
  expect_input_error([&] { parse_landmark_kinds(header + "one,Human,3,tip,x\n", "k.csv"); },
                     {"k.csv:2:", "class_index 'one'"});
  expect_input_error([&] { parse_landmark_kinds(header + "1,,3,tip,x\n", "k.csv"); },
                     {"k.csv:2:", "empty class_name"});
  expect_input_error([&] { parse_landmark_kinds(header + "1,Human,3,tip,x\n1,Human,3,joint,y\n", "k.csv"); },
                     {"k.csv:3:", "landmark 3 of class 'Human' is already listed on line 2"});
  // A control byte in a cell is escaped in the message (one line).
  expect_input_error(
      [&] { parse_landmark_kinds(header + "1,Hu\rman,3,tip,x\n1,Hu\rman,3,joint,y\n", "k.csv"); },
      {"k.csv:3:", "already listed"});
}

}  // namespace
}  // namespace reebshape::test
