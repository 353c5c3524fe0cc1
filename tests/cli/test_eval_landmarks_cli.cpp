// End-to-end behaviour of `reebshape eval-landmarks` on generated capsules and a landmarks folder
// written here (no research data): the JSON's numbers against the library's pipeline and scorer, the
// necked capsule's ends and neck found, the same output whatever -j, --ids, and refusals (one line
// on stderr, exit 2, no output file).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reebshape/eval/landmark_metrics.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/pipeline/pipeline.hpp"
#include "support/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using reebshape::testing::count_lines;
using reebshape::testing::quote;
using reebshape::testing::read_text;
using reebshape::testing::run_cli;
using reebshape::testing::scratch_dir;
using namespace reebshape;

struct Files {
  fs::path root, meshes, landmarks, classes;
  Mesh necked;
  std::uint32_t bottom = 0, top = 0, neck = 0;  ///< vertices of the necked capsule (7.off)
};

std::string vts_line(const Mesh& mesh, std::uint32_t v) {
  const Vec3 p = mesh.positions[v];
  return fmt::format("{} {} {} {}\n", v, p.x, p.y, p.z);
}

/// meshes/7.off (the necked capsule, class Capsule: tips at both ends, a joint at the neck, one
/// more joint at the top), meshes/9.off (a capsule of class Other, which has no landmark kinds),
/// landmarks/11.vts without a mesh; kinds.csv, classes.csv.
Files make_files(const std::string& name) {
  Files f;
  f.root = scratch_dir(name);
  f.meshes = f.root / "meshes";
  f.landmarks = f.root / "landmarks";
  f.classes = f.root / "classes.csv";
  fs::create_directories(f.meshes);
  fs::create_directories(f.landmarks);
  for (const auto& [kind, id] : {std::pair{"necked-capsule", "7"}, std::pair{"capsule", "9"}}) {
    const auto r = run_cli("-q generate " + std::string(kind) + " -o " +
                           quote((f.meshes / (std::string(id) + ".off")).string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  f.necked = read_mesh(f.meshes / "7.off").mesh;
  const Mesh& m = f.necked;
  double best_neck = 1e300;
  for (std::uint32_t v = 0; v < m.vertex_count(); ++v) {
    if (m.positions[v].z < m.positions[f.bottom].z) f.bottom = v;
    if (m.positions[v].z > m.positions[f.top].z) f.top = v;
    const double d = std::abs(m.positions[v].z - 2.4);  // the neck (cmd_generate.cpp)
    if (d < best_neck) best_neck = d, f.neck = v;
  }
  write_file_atomically(f.landmarks / "7.vts", vts_line(m, f.bottom) + vts_line(m, f.top) +
                                                   vts_line(m, f.neck) + vts_line(m, f.top));
  const Mesh capsule = read_mesh(f.meshes / "9.off").mesh;
  write_file_atomically(f.landmarks / "9.vts", vts_line(capsule, 0));
  write_file_atomically(f.landmarks / "11.vts", "0 0 0 0\n");
  write_file_atomically(f.landmarks / "kinds.csv",
                        "class_index,class_name,landmark,kind,description\n"
                        "1,Capsule,0,tip,bottom end\n"
                        "1,Capsule,1,tip,top end\n"
                        "1,Capsule,2,joint,the neck\n"
                        "1,Capsule,3,joint,the top end, as a joint\n");
  write_file_atomically(f.classes, "model_id,class\n7,Capsule\n9,Other\n11,Capsule\n");
  return f;
}

std::string args(const Files& f) {
  return "eval-landmarks --meshes " + quote(f.meshes.string()) + " --landmarks " +
         quote(f.landmarks.string()) + " --classes " + quote(f.classes.string());
}

TEST(CliEvalLandmarks, ScoresMatchTheLibrary) {
  const Files f = make_files("eval-landmarks");
  const fs::path out = f.root / "eval.json";
  const auto r = run_cli("-q " + args(f) + " -j 2 --json " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Capsule"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("micro"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("macro"), std::string::npos) << r.out;
  const json j = json::parse(read_text(out));
  EXPECT_EQ(j["format"], "reebshape.eval-landmarks/1");
  EXPECT_EQ(j["shapes_without_mesh"], 1);
  EXPECT_EQ(j["radius"], 0.05);
  ASSERT_EQ(j["shapes"].size(), 2u);
  const json& s = j["shapes"][0];
  EXPECT_EQ(s["id"], "7");
  EXPECT_EQ(s["class"], "Capsule");
  EXPECT_EQ(j["shapes"][1]["id"], "9");
  EXPECT_EQ(j["shapes"][1]["class"], "Other");
  EXPECT_EQ(j["shapes"][1]["tips"].size(), 0u);

  // The library on the same mesh, with the pipeline's defaults.
  const PipelineResult run = run_pipeline(f.necked, PipelineParams{}, Stage::skeleton);
  ShapeLandmarks lm;
  lm.id = "7";
  lm.class_name = "Capsule";
  lm.tips = {{0, f.necked.positions[f.bottom]}, {1, f.necked.positions[f.top]}};
  lm.joints = {{2, f.necked.positions[f.neck]}, {3, f.necked.positions[f.top]}};
  ShapeDetections det;
  for (std::uint32_t v : run.field.feature_vertices) det.feature_points.push_back(f.necked.positions[v]);
  det.articulations = articulation_contours(*run.skeleton);
  det.diagonal = referenced_bounds(f.necked).diagonal();
  const ShapeLandmarkScore want = score_shape_landmarks(lm, det);
  EXPECT_DOUBLE_EQ(s["diagonal"].get<double>(), want.diagonal);
  EXPECT_DOUBLE_EQ(s["radius"].get<double>(), want.radius);
  EXPECT_EQ(s["feature_points"], json(run.field.feature_vertices));
  EXPECT_EQ(s["articulations"], want.articulations);
  EXPECT_EQ(s["feature_points_near_tip"], want.feature_points_near_tip);
  ASSERT_EQ(s["tips"].size(), 2u);
  ASSERT_EQ(s["joints"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(s["tips"][k]["landmark"], want.tips[k].index);
    EXPECT_EQ(s["tips"][k]["found"], want.tips[k].found);
    EXPECT_DOUBLE_EQ(s["tips"][k]["distance"].get<double>(), want.tips[k].distance);
    EXPECT_EQ(s["joints"][k]["found"], want.joints[k].found);
    if (std::isfinite(want.joints[k].distance))
      EXPECT_DOUBLE_EQ(s["joints"][k]["distance"].get<double>(), want.joints[k].distance);
    else
      EXPECT_TRUE(s["joints"][k]["distance"].is_null());
  }
  EXPECT_EQ(s["tips"][0]["description"], "bottom end");
  EXPECT_EQ(s["joints"][1]["description"], "the top end, as a joint");
  // Both ends are feature points and the neck is a constriction (tests/skeleton checks it).
  EXPECT_EQ(s["tips_found"], 2);
  EXPECT_TRUE(s["joints"][0]["found"].get<bool>()) << s["joints"][0].dump();
  EXPECT_EQ(s["joints"][0]["nearest_kind"], "constriction");
  EXPECT_EQ(s["missed_tips"], json::array());

  // The summary: class Capsule, class Other (no landmarks); micro over both.
  ASSERT_EQ(j["classes"].size(), 2u);
  const json& c = j["classes"][0];
  EXPECT_EQ(c["class"], "Capsule");
  EXPECT_EQ(c["shapes"], 1);
  EXPECT_EQ(c["tips"], 2);
  EXPECT_EQ(c["tip_recall"], 1.0);
  EXPECT_EQ(c["joints"], 2);
  EXPECT_EQ(c["joints_found"], want.joints_found);
  EXPECT_FALSE(c["precision_counts"].get<bool>());
  EXPECT_TRUE(c["articulation_ratio"].is_null());  // not a class of the research data
  EXPECT_TRUE(j["classes"][1]["tip_recall"].is_null());
  EXPECT_EQ(j["overall"]["micro"]["shapes"], 2);
  EXPECT_EQ(j["overall"]["micro"]["tips_found"], 2);
  EXPECT_TRUE(j["overall"]["micro"]["tip_precision"].is_null());  // no class where it counts

  // The same numbers on one thread; --ids picks shapes.
  const fs::path one = f.root / "one.json";
  ASSERT_EQ(run_cli("-q " + args(f) + " -j 1 --json " + quote(one.string())).exit_code, 0);
  json a = json::parse(read_text(out)), b = json::parse(read_text(one));
  for (json* d : {&a, &b}) {
    d->erase("seconds");
    for (json& x : (*d)["shapes"]) x.erase("seconds");
  }
  EXPECT_EQ(a, b);
  const fs::path ids = f.root / "ids.json";
  ASSERT_EQ(run_cli("-q " + args(f) + " --ids 9 --json " + quote(ids.string())).exit_code, 0);
  const json k = json::parse(read_text(ids));
  ASSERT_EQ(k["shapes"].size(), 1u);
  EXPECT_EQ(k["shapes"][0]["id"], "9");
  EXPECT_EQ(k["shapes_without_mesh"], 0);
}

/// Runs with `files` changed by `edit`, expects exit 2, one line on stderr holding every part, and
/// no output file.
void expect_refused(const std::string& name, const std::function<void(Files&)>& edit,
                    const std::vector<std::string>& parts, const std::string& extra = "") {
  Files f = make_files(name);
  edit(f);
  const fs::path out = f.root / "eval.json";
  const auto r = run_cli("-q " + args(f) + extra + " --json " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
  EXPECT_EQ(count_lines(r.err), 1u) << name << ": " << r.err;
  for (const std::string& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << name << ": " << r.err;
  EXPECT_FALSE(fs::exists(out)) << name;
}

TEST(CliEvalLandmarks, Refusals) {
  expect_refused("el-range",
                 [](Files& f) { write_file_atomically(f.landmarks / "9.vts", "0\n999999 0 0 0\n"); },
                 {"9.vts:2:", "vertex 999999 is out of range"});
  expect_refused("el-moved", [](Files& f) { write_file_atomically(f.landmarks / "9.vts", "3 100 0 0\n"); },
                 {"9.vts:1:", "vertex 3 is at", "not at (100 0 0)"});
  expect_refused("el-syntax", [](Files& f) { write_file_atomically(f.landmarks / "9.vts", "3 0 0\n"); },
                 {"9.vts:1:", "coordinates"});
  expect_refused("el-class",
                 [](Files& f) { write_file_atomically(f.classes, "model_id,class\n7,Capsule\n"); },
                 {"classes.csv", "no class for shape 9"});
  expect_refused("el-count",
                 [](Files& f) {
                   write_file_atomically(f.landmarks / "7.vts",
                                         vts_line(f.necked, f.bottom) + vts_line(f.necked, f.top));
                 },
                 {"kinds.csv:4:", "landmark 2 of class Capsule", "7.vts has 2 line(s)"});
  expect_refused("el-kinds",
                 [](Files& f) {
                   write_file_atomically(
                       f.landmarks / "kinds.csv",
                       "class_index,class_name,landmark,kind,description\n1,Capsule,0,end,x\n");
                 },
                 {"kinds.csv:2:", "tip or joint"});
  expect_refused(
      "el-ids", [](Files&) {}, {"--ids 13", "no", "13.vts"}, " --ids 13");
  expect_refused(
      "el-ids-mesh", [](Files&) {}, {"--ids 11", "no mesh"}, " --ids 11");
  expect_refused(
      "el-weld", [](Files&) {}, {"--weld"}, " --weld 1e-9");
  expect_refused("el-empty",
                 [](Files& f) { fs::remove_all(f.landmarks), fs::create_directories(f.landmarks); },
                 {"kinds.csv"});
}

}  // namespace
