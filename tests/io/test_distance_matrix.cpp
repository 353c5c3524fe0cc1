// distances.csv and classes.csv (distance_matrix.hpp): exact round trips, rows in any order, the
// writer's refusals, and a one-line "file:line: what" for every malformed input.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "io_test_util.hpp"
#include "reebshape/io/distance_matrix.hpp"

namespace reebshape::test {
namespace {

TEST(DistanceMatrixCsv, RoundTripIsExact) {
  TempDir dir;
  std::mt19937_64 rng(7);
  const std::size_t n = 9;
  DistanceMatrix m;
  for (std::size_t i = 0; i < n; ++i)
    m.ids.push_back(i % 2 ? "model_" + std::to_string(i) : std::to_string(i));
  const std::vector<double> special = {0.0,
                                       -0.0,
                                       1.0 / 3,
                                       1e-300,
                                       1e300,
                                       5e-324,
                                       std::numeric_limits<double>::max(),
                                       0.1,
                                       2.5,
                                       std::numeric_limits<double>::infinity()};
  std::uniform_real_distribution<double> u(0, 1e6);
  for (std::size_t k = 0; k < n * n; ++k) m.values.push_back(k < special.size() ? special[k] : u(rng));
  write_distance_matrix(dir / "d.csv", m);
  const DistanceMatrix back = read_distance_matrix(dir / "d.csv");
  EXPECT_EQ(back.ids, m.ids);
  ASSERT_EQ(back.values.size(), m.values.size());
  for (std::size_t k = 0; k < m.values.size(); ++k)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.values[k]), std::bit_cast<std::uint64_t>(m.values[k] + 0.0))
        << k;
  // The same text from the span overload, and nothing but the file left in the folder.
  EXPECT_EQ(read_whole(dir / "d.csv"), encode_distance_matrix(m.ids, m.values));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
  EXPECT_EQ(encode_distance_matrix(std::vector<std::string>{"a", "b"}, std::vector<double>{0, 0.5, 1, 0}),
            "id,a,b\na,0,0.5\nb,1,0\n");
}

TEST(DistanceMatrixCsv, RowsInAnyOrderCommentsAndSpaces) {
  const DistanceMatrix m = parse_distance_matrix(
      "# made by hand\r\nid, x ,y,z\r\n\nz,7,8,9\ny,4,5,6\n# a comment\nx, 1 ,2,3e0\n", "d.csv");
  EXPECT_EQ(m.ids, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(m.values, (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(m.at(2, 0), 7);
  const DistanceMatrix empty = parse_distance_matrix("id\n", "e.csv");
  EXPECT_EQ(empty.size(), 0u);
}

TEST(DistanceMatrixCsv, MalformedInputNamesFileAndLine) {
  const auto bad = [](const std::string& text, std::initializer_list<std::string_view> parts) {
    expect_input_error([&] { parse_distance_matrix(text, "d.csv"); }, parts);
  };
  bad("", {"d.csv: no rows", "id,<id1>"});
  bad("model,a,b\na,0,1\nb,1,0\n", {"d.csv:1:", "expected the header", "'model'"});
  bad("id,a,,b\n", {"d.csv:1:", "empty id in column 3"});
  bad("id,a,b,a\n", {"d.csv:1:", "id 'a' appears twice (columns 2 and 4)"});
  bad("id,a,b\na,0,1\nb,1\n", {"d.csv:3:", "2 cells, expected 3"});
  bad("id,a,b\na,0,1,2\n", {"d.csv:2:", "4 cells, expected 3"});
  bad("id,a,b\na,0,1\nc,1,0\n", {"d.csv:3:", "row id 'c' is not in the header"});
  bad("id,a,b\na,0,1\n\na,1,0\n", {"d.csv:4:", "a second row for id 'a' (the first is on line 2)"});
  bad("id,a,b\na,0,\nb,1,0\n", {"d.csv:2:", "column 3 (id 'b'): missing distance"});
  bad("id,a,b\na,0,x1\nb,1,0\n", {"d.csv:2:", "column 3 (id 'b'): not a number: 'x1'"});
  bad("id,a,b\na,0,1.5.2\nb,1,0\n", {"d.csv:2:", "not a number: '1.5.2'"});
  bad("id,a,b\na,0,1\nb,nan,0\n", {"d.csv:3:", "column 2 (id 'a'): NaN distance"});
  bad("id,a,b\na,0,1\nb,-0.5,0\n", {"d.csv:3:", "column 2 (id 'a'): negative distance -0.5"});
  bad("id,a,b\na,0,1\n", {"d.csv: no row for id 'b'"});
  expect_input_error([] { read_distance_matrix("/nonexistent/d.csv"); }, {"/nonexistent/d.csv"});
}

TEST(DistanceMatrixCsv, WriterRefusesWhatCannotBeReadBack) {
  const auto refuses = [](std::vector<std::string> ids, std::vector<double> values, const std::string& part) {
    try {
      encode_distance_matrix(ids, values);
      ADD_FAILURE() << "no error for " << part;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refuses({"a", "b"}, {0, 1, 1}, "2 ids but 3 distances");
  refuses({"a", "a"}, {0, 1, 1, 0}, "appears twice");
  refuses({"a", "b,c"}, {0, 1, 1, 0}, "a comma or a line break");
  refuses({"a", ""}, {0, 1, 1, 0}, "an empty id");
  refuses({"#a", "b"}, {0, 1, 1, 0}, "leading '#'");
  refuses({"a ", "b"}, {0, 1, 1, 0}, "spaces at its ends");
  refuses({"a", "b"}, {0, std::nan(""), 1, 0}, "row 'a', column 'b': NaN distance");
  refuses({"a", "b"}, {0, 1, -1, 0}, "row 'b', column 'a': negative distance");
  TempDir dir;
  EXPECT_THROW(write_distance_matrix(dir / "d.csv", std::vector<std::string>{"a"}, std::vector<double>{-1}),
               Error);
  EXPECT_FALSE(fs::exists(dir / "d.csv"));
}

TEST(ModelClassesCsv, HeaderOptionalAndRefusals) {
  const std::vector<ModelClass> c = parse_model_classes("model_id,class\n1,Human\n# x\n2 , Cup\n", "c.csv");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].id, "2");
  EXPECT_EQ(c[1].cls, "Cup");
  EXPECT_EQ(parse_model_classes("1,Human\n", "c.csv").size(), 1u);
  expect_input_error([] { parse_model_classes("model_id,class\n1,Human\n3\n", "c.csv"); },
                     {"c.csv:3:", "expected \"model_id,class\""});
  expect_input_error([] { parse_model_classes("1,Human,extra\n", "c.csv"); }, {"c.csv:1:"});
  expect_input_error([] { parse_model_classes("1,\n", "c.csv"); }, {"c.csv:1:"});
  expect_input_error([] { parse_model_classes("1,Human\n2,Cup\n1,Cup\n", "c.csv"); },
                     {"c.csv:3:", "model '1' listed twice (first on line 1)"});
}

}  // namespace
}  // namespace reebshape::test
