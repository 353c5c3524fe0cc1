// End-to-end behaviour of `reebshape skeleton`: the documented JSON, every output file, the neck of a
// generated capsule, and refusals (exit 2, one line, no output left behind).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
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
using reebshape::testing::source_path;

TEST(CliSkeleton, NeckedCapsuleEveryOutput) {
  const auto dir = scratch_dir("skeleton-outputs");
  const std::string mesh = (dir / "necked.ply").string();
  ASSERT_EQ(run_cli("generate necked-capsule --resolution 16 -o " + quote(mesh)).exit_code, 0);
  const fs::path out = dir / "s.json", png = dir / "s.png", obj = dir / "s.obj", plots = dir / "plots",
                 arcs = dir / "v.txt";
  const auto r =
      run_cli("skeleton " + quote(mesh) + " --field height --axis 0.0003,0.0002,1 -o " + quote(out.string()) +
              " --png " + quote(png.string()) + " --size 320x240 --obj " + quote(obj.string()) +
              " --plot-dir " + quote(plots.string()) + " --vertex-arcs " + quote(arcs.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 constriction"), std::string::npos) << r.out;
  const json j = json::parse(read_text(out));
  EXPECT_EQ(j["format"], "reebshape.skeleton/1");
  EXPECT_EQ(j["field"]["name"], "height");
  for (const char* key :
       {"nodes", "arcs", "constrictions", "junctions", "joints", "bones", "seconds", "parameters"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* step : {"read", "field", "reeb", "contours", "measures", "constrictions", "total"})
    EXPECT_TRUE(j["seconds"].contains(step)) << step;
  ASSERT_EQ(j["arcs"].size(), 1u);
  const json& arc = j["arcs"][0];
  ASSERT_GT(arc["samples"].size(), 10u);
  for (const char* g : {"perimeter", "curvature", "area", "scaled_perimeter", "swept_area"})
    EXPECT_TRUE(arc["samples"][0]["g"].contains(g)) << g;
  ASSERT_EQ(j["constrictions"].size(), 1u);
  const json& c = j["constrictions"][0];
  EXPECT_NEAR(c["centroid"][2].get<double>(), 2.4, 0.12);  // the neck's height, within 2 % of 6
  EXPECT_GT(c["contour"].size(), 10u);
  EXPECT_TRUE(j["junctions"].empty());  // a capsule along its axis has no saddle
  EXPECT_NE(r.out.find("0 junctions"), std::string::npos) << r.out;
  EXPECT_EQ(j["joints"].size(), j["nodes"].size() + j["constrictions"].size() + j["junctions"].size());
  EXPECT_EQ(j["joints"].back()["kind"], "constriction");
  EXPECT_EQ(j["bones"].size(), 2u);
  for (const json& n : j["nodes"])
    for (const char* key : {"id", "type", "value", "position", "vertex"}) EXPECT_TRUE(n.contains(key)) << key;
  // OBJ: one point per joint, one polyline per bone.
  const std::string o = read_text(obj);
  EXPECT_EQ(count_lines(o, "p "), j["joints"].size());
  EXPECT_EQ(count_lines(o, "l "), 2u);
  // Pictures and plots are PNG files.
  EXPECT_EQ(read_text(png).substr(1, 3), "PNG");
  EXPECT_EQ(read_text(plots / "arc_000.png").substr(1, 3), "PNG");
  // One arc id per vertex.
  EXPECT_EQ(count_lines(read_text(arcs)), static_cast<std::size_t>(16 * 8 * 16 * 3 + 2));
}

TEST(CliSkeleton, BundledHumanHasItsLimbs) {
  const auto dir = scratch_dir("skeleton-human");
  const fs::path out = dir / "h.json";
  const auto r = run_cli("-q skeleton " + quote(source_path("data/human/human_man.obj").string()) + " -o " +
                         quote(out.string()) + " --check-inside");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(read_text(out));
  std::size_t minima = 0;
  for (const json& n : j["nodes"]) minima += n["type"] == "minimum";
  EXPECT_EQ(minima, 5u);  // head, hands and feet: the feature points
  EXPECT_EQ(j["loops"], 0);
  EXPECT_EQ(j["inside"]["inside"], j["inside"]["points"]);  // the embedding stays in the body
  // Joints: the nodes (one root: one component), then the constrictions and the junctions where
  // the limbs join, each at its contour on its arc; every bone runs between two joints.
  EXPECT_GE(j["junctions"].size(), 1u);
  ASSERT_EQ(j["joints"].size(), j["nodes"].size() + j["constrictions"].size() + j["junctions"].size());
  std::size_t roots = 0;
  for (const json& joint : j["joints"]) {
    const std::string kind = joint["kind"];
    roots += kind == "root";
    if (kind == "constriction" || kind == "junction") {
      const json& cut = j[kind + "s"][joint[kind].get<std::size_t>()];
      EXPECT_EQ(joint["arc"], cut["arc"]);
      EXPECT_EQ(joint["contour"], cut["contour"]);
      EXPECT_FALSE(joint["contour"].empty());
    } else {
      EXPECT_EQ(joint["node"], joint["id"]);
    }
  }
  EXPECT_EQ(roots, 1u);
  EXPECT_EQ(j["bones"].size(), j["arcs"].size() + j["constrictions"].size() + j["junctions"].size());

  // --junctions false: none, and joints at the nodes and constrictions only.
  const auto off = run_cli("-q skeleton " + quote(source_path("data/human/human_man.obj").string()) + " -o " +
                           quote(out.string()) + " --junctions false");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const json k = json::parse(read_text(out));
  EXPECT_TRUE(k["junctions"].empty());
  EXPECT_EQ(k["parameters"]["junctions"], false);
  EXPECT_EQ(k["joints"].size(), k["nodes"].size() + k["constrictions"].size());
  EXPECT_EQ(k["constrictions"], j["constrictions"]);
}

TEST(CliSkeleton, ConstrictionOptionsAreWritten) {
  // The defaults, then every constriction option and the features' --refine at values of their own:
  // the JSON's parameters hold what was asked, each constriction says whether it is fine.
  const auto dir = scratch_dir("skeleton-constriction-options");
  const std::string mesh = (dir / "necked.ply").string();
  ASSERT_EQ(run_cli("generate necked-capsule --resolution 12 -o " + quote(mesh)).exit_code, 0);
  const fs::path out = dir / "s.json";
  auto r = run_cli("-q skeleton " + quote(mesh) + " -o " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = json::parse(read_text(out));
  EXPECT_EQ(j["parameters"]["min_rise"], 0.002);
  EXPECT_EQ(j["parameters"]["taper_prominence"], 0.05);
  EXPECT_EQ(j["parameters"]["fine_curvature_radius"], 0.0);
  EXPECT_EQ(j["field"]["parameters"]["refine"], true);
  ASSERT_FALSE(j["constrictions"].empty());
  for (const json& k : j["constrictions"]) EXPECT_EQ(k["fine"], false);  // one scale only

  r = run_cli(
      "-q skeleton " + quote(mesh) + " -o " + quote(out.string()) +
      " --min-rise 0.001 --taper-prominence 0.08 --fine-curvature-radius 0.5 --perimeter-tolerance 0.2"
      " --refine false");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = json::parse(read_text(out));
  EXPECT_EQ(j["parameters"]["min_rise"], 0.001);
  EXPECT_EQ(j["parameters"]["taper_prominence"], 0.08);
  EXPECT_EQ(j["parameters"]["fine_curvature_radius"], 0.5);
  EXPECT_EQ(j["parameters"]["perimeter_tolerance"], 0.2);
  EXPECT_EQ(j["field"]["parameters"]["refine"], false);
  for (const json& k : j["constrictions"]) EXPECT_TRUE(k["fine"].is_boolean());

  // The help says what perimeter_tolerance is now.
  const auto help = run_cli("skeleton --help");
  EXPECT_NE(help.out.find("kept for compatibility"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--refine"), std::string::npos) << help.out;
}

TEST(CliSkeleton, JunctionFlareOptionsAreWritten) {
  // The defaults (JunctionParams'), then --junction-core-share, --junction-widening and
  // --junction-min-length at values of their own, in skeleton/1 and in segmentation/1's skeleton;
  // each constriction says whether it is a neck.
  const auto dir = scratch_dir("skeleton-junction-options");
  const std::string mesh = (dir / "necked.ply").string();
  ASSERT_EQ(run_cli("generate necked-capsule --resolution 12 -o " + quote(mesh)).exit_code, 0);
  const fs::path out = dir / "s.json";
  auto r = run_cli("-q skeleton " + quote(mesh) + " -o " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = json::parse(read_text(out));
  EXPECT_EQ(j["parameters"]["junction_core_share"], 1.0 / 3);
  EXPECT_EQ(j["parameters"]["junction_widening"], 2.5);
  EXPECT_EQ(j["parameters"]["junction_min_length"], 0.0);
  ASSERT_FALSE(j["constrictions"].empty());
  bool necks = false;
  for (const json& k : j["constrictions"]) {
    ASSERT_TRUE(k["neck"].is_boolean());
    necks = necks || k["neck"].get<bool>();
  }
  EXPECT_TRUE(necks);  // the capsule's necks narrow

  const std::string options = " --junction-core-share 0.5 --junction-widening 1 --junction-min-length 2.25";
  r = run_cli("-q skeleton " + quote(mesh) + " -o " + quote(out.string()) + options);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = json::parse(read_text(out));
  EXPECT_EQ(j["parameters"]["junction_core_share"], 0.5);
  EXPECT_EQ(j["parameters"]["junction_widening"], 1.0);
  EXPECT_EQ(j["parameters"]["junction_min_length"], 2.25);

  const fs::path hierarchy = dir / "h.json";
  r = run_cli("-q segment " + quote(mesh) + " -o " + quote((dir / "s.seg").string()) + " --hierarchy " +
              quote(hierarchy.string()) + options);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = json::parse(read_text(hierarchy));
  EXPECT_EQ(j["skeleton"]["junction_core_share"], 0.5);
  EXPECT_EQ(j["skeleton"]["junction_widening"], 1.0);
  EXPECT_EQ(j["skeleton"]["junction_min_length"], 2.25);

  const auto help = run_cli("skeleton --help");
  for (const char* option : {"--junction-core-share", "--junction-widening", "--junction-min-length"})
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
}

TEST(CliSkeleton, Refusals) {
  const auto dir = scratch_dir("skeleton-refusals");
  const fs::path out = dir / "s.json";
  const std::string torus = source_path("data/torus/torus.obj").string();
  const auto expect_refused = [&](const std::string& args, const char* what) {
    SCOPED_TRACE(what);
    fs::remove(out);
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_FALSE(fs::exists(out));
  };
  const fs::path bad = dir / "bad.off";
  std::ofstream(bad) << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  expect_refused("skeleton " + quote(bad.string()) + " -o " + quote(out.string()), "truncated mesh");
  expect_refused("skeleton " + quote(torus), "nothing to do");
  expect_refused("skeleton " + quote(torus) + " --g girth -o " + quote(out.string()), "unknown measure");
  expect_refused("skeleton " + quote(torus) + " --curvature-radius 0 -o " + quote(out.string()),
                 "zero radius");
  expect_refused("skeleton " + quote(torus) + " -o " + quote((dir / "no" / "s.json").string()), "no folder");
  expect_refused("skeleton " + quote(torus) + " --junction-share 1.5 -o " + quote(out.string()),
                 "share above 1");
  expect_refused("skeleton " + quote(torus) + " --junction-offset -1 -o " + quote(out.string()),
                 "negative offset");
  expect_refused("skeleton " + quote(torus) + " --junctions maybe -o " + quote(out.string()),
                 "not a boolean");
  expect_refused("skeleton " + quote(torus) + " --min-rise -0.001 -o " + quote(out.string()),
                 "negative rise");
  expect_refused("skeleton " + quote(torus) + " --taper-prominence -1 -o " + quote(out.string()),
                 "negative taper prominence");
  expect_refused("skeleton " + quote(torus) + " --fine-curvature-radius 5 -o " + quote(out.string()),
                 "fine radius above 4");
  expect_refused("skeleton " + quote(torus) + " --fine-curvature-radius -0.5 -o " + quote(out.string()),
                 "negative fine radius");
  expect_refused("skeleton " + quote(torus) + " --refine maybe -o " + quote(out.string()),
                 "refine not a boolean");
  expect_refused("skeleton " + quote(torus) + " --junction-core-share 1.01 -o " + quote(out.string()),
                 "core share above 1");
  expect_refused("skeleton " + quote(torus) + " --junction-core-share -0.1 -o " + quote(out.string()),
                 "negative core share");
  expect_refused("skeleton " + quote(torus) + " --junction-widening 0.99 -o " + quote(out.string()),
                 "widening below 1");
  expect_refused("skeleton " + quote(torus) + " --junction-widening nan -o " + quote(out.string()),
                 "widening not a number");
  expect_refused("skeleton " + quote(torus) + " --junction-min-length -1 -o " + quote(out.string()),
                 "negative min length");
}

}  // namespace
