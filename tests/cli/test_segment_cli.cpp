// End-to-end behaviour of `reebshape segment` and `segment-all`: every output, the neck of a
// generated capsule as the one cut, and refusals (exit 2, one line, no output left behind).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using reebshape::testing::count_lines;
using reebshape::testing::quote;
using reebshape::testing::read_text;
using reebshape::testing::run_cli;
using reebshape::testing::scratch_dir;

std::set<std::string> labels_of(const fs::path& seg) {
  std::set<std::string> out;
  std::istringstream in(read_text(seg));
  for (std::string line; std::getline(in, line);) out.insert(line);
  return out;
}

TEST(CliSegment, NeckedCapsuleEveryOutput) {
  const auto dir = scratch_dir("segment-outputs");
  const std::string mesh = (dir / "necked.ply").string();
  ASSERT_EQ(run_cli("generate necked-capsule --resolution 16 -o " + quote(mesh)).exit_code, 0);
  const fs::path seg = dir / "s.seg", h = dir / "h.json", png = dir / "s.png", ply = dir / "s.ply";
  const auto r = run_cli("segment " + quote(mesh) + " --field height --axis 0.0003,0.0002,1 -o " +
                         quote(seg.string()) + " --hierarchy " + quote(h.string()) + " --png " +
                         quote(png.string()) + " --size 320x240 --ply " + quote(ply.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(read_text(h));
  EXPECT_EQ(j["format"], "reebshape.segmentation/1");
  const std::size_t faces = j["mesh"]["faces"].get<std::size_t>();
  EXPECT_EQ(count_lines(read_text(seg), ""), faces);
  EXPECT_EQ(labels_of(seg), (std::set<std::string>{"0", "1"}));
  ASSERT_EQ(j["levels"].size(), 4u);
  EXPECT_EQ(j["levels"][3]["segments"].size(), 2u);
  EXPECT_EQ(j["levels"][0]["segments"].size(), 1u);
  for (const json& s : j["segments"])
    for (const char* key :
         {"id", "level", "parent", "children", "faces", "area", "core", "bounding_constrictions"})
      EXPECT_TRUE(s.contains(key)) << key;
  // The two finest segments are bounded by the neck's contour.
  for (const json& id : j["levels"][3]["segments"]) {
    const json& s = j["segments"][id.get<std::size_t>()];
    ASSERT_EQ(s["bounding_constrictions"].size(), 1u);
    EXPECT_GT(s["bounding_constrictions"][0]["contour"].size(), 10u);
  }
  EXPECT_EQ(read_text(png).substr(1, 3), "PNG");
  EXPECT_EQ(read_text(ply).substr(0, 3), "ply");
  // --segments 1 and --level 2 both give one segment here.
  for (const char* extra : {" --segments 1", " --level 2"}) {
    ASSERT_EQ(run_cli("segment " + quote(mesh) + " --field height --axis 0.0003,0.0002,1 -o " +
                      quote(seg.string()) + extra)
                  .exit_code,
              0);
    EXPECT_EQ(labels_of(seg).size(), 1u) << extra;
  }
}

TEST(CliSegment, RefusesAndLeavesNothing) {
  const auto dir = scratch_dir("segment-refusals");
  const std::string mesh = (dir / "capsule.ply").string();
  ASSERT_EQ(run_cli("generate capsule --resolution 8 -o " + quote(mesh)).exit_code, 0);
  auto r = run_cli("segment " + quote(mesh));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.err, ""), 1u) << r.err;
  const fs::path bad = dir / "bad.off";
  { std::ofstream(bad) << "OFF\n3 1 0\n0 0 0\n1 0 0\n"; }
  const fs::path seg = dir / "bad.seg";
  r = run_cli("segment " + quote(bad.string()) + " -o " + quote(seg.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.off"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(seg));
}

TEST(CliSegmentAll, FolderWithOneBadMesh) {
  const auto dir = scratch_dir("segment-all");
  const fs::path in = dir / "in", out = dir / "out";
  fs::create_directories(in);
  ASSERT_EQ(run_cli("generate necked-capsule --resolution 12 -o " + quote((in / "a.ply").string())).exit_code,
            0);
  { std::ofstream(in / "b.off") << "OFF\n3 1 0\n0 0 0\n"; }
  const auto r = run_cli("-q segment-all " + quote(in.string()) + " -o " + quote(out.string()) + " -j 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("b.off"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "a.seg"));
  EXPECT_FALSE(fs::exists(out / "b.seg"));
  const json j = json::parse(read_text(out / "segment-all.json"));
  EXPECT_EQ(j["meshes"], 2);
  EXPECT_EQ(j["failed"], 1);
}

}  // namespace
