// End-to-end behaviour of the `reebshape` command line.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"

namespace {

using nlohmann::json;
using reebshape::testing::quote;
using reebshape::testing::run_cli;
using reebshape::testing::scratch_dir;
using reebshape::testing::source_path;

json info_json(const std::string& path_args) {
  const auto r = run_cli("info --json " + path_args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json::parse(r.out);
}

struct Expected {
  const char* kind;
  const char* extra;
  long long chi;
  json genus;  // null when not defined
  std::size_t boundary_loops, non_manifold_edges, non_manifold_vertices, components;
  bool orientable;
};

void PrintTo(const Expected& e, std::ostream* os) {
  *os << e.kind << " " << e.extra;
}

class GeneratedSurface : public ::testing::TestWithParam<Expected> {};

TEST_P(GeneratedSurface, InfoReportsTheKnownTopology) {
  const Expected& e = GetParam();
  const auto dir = scratch_dir(std::string("gen-") + e.kind);
  const std::string off = (dir / "s.off").string();
  const auto g = run_cli(std::string("generate ") + e.kind + " " + e.extra + " -o " + quote(off));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const json j = info_json(quote(off));
  EXPECT_EQ(j["euler_characteristic"], e.chi);
  EXPECT_EQ(j["genus"], e.genus);
  EXPECT_EQ(j["boundary_loops"], e.boundary_loops);
  EXPECT_EQ(j["non_manifold_edges"], e.non_manifold_edges);
  EXPECT_EQ(j["non_manifold_vertices"], e.non_manifold_vertices);
  EXPECT_EQ(j["components"], e.components);
  EXPECT_EQ(j["orientable"], e.orientable);
  EXPECT_EQ(j["components_detail"].size(), e.components);
}

INSTANTIATE_TEST_SUITE_P(
    Cli, GeneratedSurface,
    ::testing::Values(Expected{"sphere", "--resolution 16", 2, 0, 0, 0, 0, 1, true},
                      Expected{"torus", "--resolution 12", 0, 1, 0, 0, 0, 1, true},
                      Expected{"genus", "--genus 2 --resolution 2", -2, 2, 0, 0, 0, 1, true},
                      Expected{"genus", "--genus 5 --resolution 1", -8, 5, 0, 0, 0, 1, true},
                      Expected{"cylinder", "--resolution 8", 0, 0, 2, 0, 0, 1, true},
                      Expected{"disk", "--resolution 8", 1, 0, 1, 0, 0, 1, true},
                      Expected{"mobius", "--resolution 12", 0, nullptr, 1, 0, 0, 1, false},
                      Expected{"nonmanifold-edge", "", 1, nullptr, 2, 1, 2, 1, true},
                      Expected{"components", "--resolution 8", 2, nullptr, 2, 0, 0, 3, true}),
    [](const auto& info) {
      std::string n = std::string(info.param.kind) + "_" + std::to_string(info.index);
      for (char& c : n)
        if (!isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

// The bundled open meshes, with the invariants their README states.
TEST(CliOpenMeshes, TopologyOfBundledMeshes) {
  const json torus = info_json(quote(source_path("data/torus/torus.obj")));
  EXPECT_EQ(torus["genus"], 1);
  EXPECT_EQ(torus["euler_characteristic"], 0);
  const json skull = info_json(quote(source_path("data/skull/skull_low_resolution.obj")));
  EXPECT_EQ(skull["genus"], 2);
  EXPECT_EQ(skull["boundary_loops"], 0);
  const json plane = info_json(quote(source_path("data/plane/plane_holes.obj")));
  EXPECT_EQ(plane["boundary_loops"], 27);
  EXPECT_EQ(plane["components"], 1);
  const json snowden = info_json(quote(source_path("data/snowden-npm/snowden-hi.off")));
  EXPECT_EQ(snowden["non_manifold_edges"], 88);
  EXPECT_EQ(snowden["components"], 4);
  EXPECT_EQ(snowden["genus"], nullptr);
  const json human = info_json(quote(source_path("data/human/human_man.obj")));
  EXPECT_EQ(human["genus"], 0);
  EXPECT_TRUE(human["volume"].is_number());
  const json hand = info_json(quote(source_path("data/hand/hand_lowres.obj")));
  EXPECT_EQ(hand["boundary_loops"], 1);
  EXPECT_TRUE(hand["volume"].is_null());
}

TEST(CliInfo, JsonHasEveryDocumentedKey) {
  const json j = info_json(quote(source_path("data/cube/cube.obj")));
  for (const char* key : {"file",
                          "format",
                          "vertices",
                          "faces",
                          "edges",
                          "components",
                          "boundary_edges",
                          "boundary_loops",
                          "non_manifold_edges",
                          "non_manifold_vertices",
                          "degenerate_faces",
                          "duplicate_faces",
                          "unreferenced_vertices",
                          "euler_characteristic",
                          "orientable",
                          "genus",
                          "components_detail",
                          "bbox",
                          "area",
                          "volume",
                          "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["volume"].get<double>(), 8.0, 1e-6);  // the bundled cube spans [-1, 1]^3
}

TEST(CliInfo, VerboseLogsGoToStderrAndJsonStaysPure) {
  const auto r = run_cli("-v info --json " + quote(source_path("data/cube/cube.obj")));
  ASSERT_EQ(r.exit_code, 0);
  json parsed;
  EXPECT_NO_THROW(parsed = json::parse(r.out));
  EXPECT_NE(r.err.find("read:"), std::string::npos) << r.err;
}

TEST(CliInfo, SeveralMeshesGiveAnArray) {
  const auto r = run_cli("info --json " + quote(source_path("data/cube/cube.obj")) + " " +
                         quote(source_path("data/cube/cube_no_bottom.obj")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  EXPECT_EQ(j[1]["boundary_loops"], 1);
}

TEST(CliBadInput, MalformedFilesExitTwoWithOneLine) {
  const auto dir = scratch_dir("bad");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"empty.off", ""},
      {"truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n"},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"},
      {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"},
      {"token.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"},
      {"huge.off", "OFF\n4000000000 4000000000 0\n0 0 0\n"},
      {"garbage.ply",
       std::string("ply\nformat binary_little_endian 1.0\nelement vertex 99999999\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n\x01\x02\x03",
                   120)},
      {"unknown.xyz", "1 2 3\n"},
  };
  for (const auto& [name, content] : cases) {
    const auto path = dir / name;
    std::ofstream(path, std::ios::binary) << content;
    const auto r = run_cli("info " + quote(path.string()));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << name;
  }
  const auto missing = run_cli("info " + quote((dir / "missing.off").string()));
  EXPECT_EQ(missing.exit_code, 2);
}

TEST(CliBadInput, NoPartialOutputFile) {
  const auto dir = scratch_dir("nopartial");
  const auto bad = dir / "bad.off";
  std::ofstream(bad) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n";
  EXPECT_EQ(run_cli("repair " + quote(bad.string()) + " " + quote((dir / "out.off").string())).exit_code, 2);
  EXPECT_EQ(run_cli("render " + quote(bad.string()) + " -o " + quote((dir / "out.png").string())).exit_code,
            2);
  // A scalar file of the wrong length is bad input too.
  const auto scalar = dir / "s.txt";
  std::ofstream(scalar) << "1\n2\n";
  EXPECT_EQ(run_cli("render " + quote(source_path("data/cube/cube.obj").string()) + " --vertex-scalar " +
                    quote(scalar.string()) + " -o " + quote((dir / "out.png").string()))
                .exit_code,
            2);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_TRUE(entry.path().filename() == "bad.off" || entry.path().filename() == "s.txt") << entry.path();
}

TEST(CliUsage, UnknownOptionExitsTwo) {
  const auto r = run_cli("info --no-such-flag x.off");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(run_cli("--help").exit_code, 0);
}

TEST(CliRepair, WeldsAnUnweldedSurfaceAndOrientsIt) {
  // The teapot's 32 patches are not welded: welding closes seams, so fewer vertices and loops.
  const auto dir = scratch_dir("repair");
  const auto in = source_path("data/teapot-npm/teapot.off");
  const json before = info_json(quote(in.string()));
  const auto out = dir / "teapot.ply";
  const auto r = run_cli("repair --weld 1e-6 " + quote(in.string()) + " " + quote(out.string()) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json counts = json::parse(r.out);
  EXPECT_GT(counts["welded_vertices"].get<int>(), 0);
  const json after = info_json(quote(out.string()));
  EXPECT_LT(after["vertices"].get<int>(), before["vertices"].get<int>());
  EXPECT_LT(after["boundary_loops"].get<int>(), before["boundary_loops"].get<int>());
}

TEST(CliRender, WritesAPng) {
  const auto dir = scratch_dir("render");
  const auto png = dir / "skull.png";
  const auto r = run_cli("render " + quote(source_path("data/skull/skull_low_resolution.obj").string()) +
                         " -o " + quote(png.string()) + " --size 320x240 --view front");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = reebshape::testing::read_text(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

}  // namespace

namespace {

TEST(CliField, FeaturePointsOfTheBundledHumans) {
  for (const char* mesh : {"data/human/human_man.obj", "data/human/human_woman.obj"}) {
    const auto r = run_cli("field " + quote(source_path(mesh).string()) + " --type features --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["feature_point_count"], 5) << mesh << ": head, two hands, two feet";
  }
}

TEST(CliField, FeaturesOptionsInTheReport) {
  const std::string mesh = quote(source_path("data/human/human_man.obj").string());
  const auto r = run_cli("field " + mesh + " --type features --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json p = json::parse(r.out)["parameters"];
  EXPECT_EQ(p["refine"], true);  // FeaturePointParams' default
  EXPECT_EQ(p["merge"], 0.1);
  const auto off = run_cli("field " + mesh + " --type features --refine false --merge 0.15 --json");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const json q = json::parse(off.out)["parameters"];
  EXPECT_EQ(q["refine"], false);
  EXPECT_EQ(q["merge"], 0.15);
}

TEST(CliField, WritesOneValuePerVertexAndRefusesBadSources) {
  const auto dir = scratch_dir("field");
  const auto mesh = source_path("data/torus/torus.obj").string();
  const auto out = dir / "d.txt";
  const auto r =
      run_cli("field " + quote(mesh) + " --type geodesic --sources 0,10 -o " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = reebshape::testing::read_text(out);
  const json info = info_json(quote(mesh));
  EXPECT_EQ(static_cast<long>(std::count(text.begin(), text.end(), '\n')), info["vertices"].get<long>());
  const auto bad = run_cli("field " + quote(mesh) + " --type geodesic --sources 999999 -o " +
                           quote((dir / "bad.txt").string()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("999999"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.txt"));
}

}  // namespace
