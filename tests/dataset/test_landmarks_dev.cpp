// The hand-placed landmarks of ../shared/data/research/landmarks-dev.tar.xz on the meshes of
// shapes-dev.tar.xz: every .vts reads, indexes its mesh at the positions it says, covers the
// landmarks kinds.csv lists for its class; the class names agree with classes.csv and with the
// articulation counts of landmark_dev_classes(); and `eval-landmarks` on one shape of each class
// with joints. Academic-use data: read from ../shared at test time, never committed; the tests skip,
// saying so, when it is absent. The whole evaluation over the 190 shapes: bench/run_landmarks.sh.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reebshape/eval/landmark_metrics.hpp"
#include "reebshape/io/distance_matrix.hpp"
#include "reebshape/io/landmark_files.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "shapes_dev.hpp"
#include "support/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using reebshape::testing::quote;
using reebshape::testing::read_text;
using reebshape::testing::run_cli;
using namespace reebshape;

/// landmarks-dev unpacked into the binary folder (once: the .unpacked marker), or nullopt when the
/// archive is absent (`error` set when tar fails).
std::optional<fs::path> landmarks_dev_root(std::string& error) {
  const fs::path archive = fs::path(REEBSHAPE_SHARED_DATA) / "research" / "landmarks-dev.tar.xz";
  if (!fs::exists(archive)) return std::nullopt;
  const fs::path root = fs::path(REEBSHAPE_BINARY_DIR) / "landmarks-dev";
  if (!fs::exists(root / ".unpacked")) {
    fs::create_directories(root);
    const std::string cmd = "tar -xJf " + quote(archive.string()) + " -C " + quote(root.string());
    if (std::system(cmd.c_str()) != 0) {
      error = "failed: " + cmd;
      return std::nullopt;
    }
    std::ofstream(root / ".unpacked") << "ok\n";
  }
  return root;
}

struct Data {
  fs::path shapes, landmarks;
};

/// Both sets, or a reason to skip in `skip` (empty with `error` set when unpacking failed).
std::optional<Data> research_data(std::string& skip, std::string& error) {
  const std::optional<fs::path> shapes = reebshape::testing::shapes_dev_root("shapes-dev-landmarks", error);
  if (!shapes) {
    if (error.empty()) skip = "no shapes-dev.tar.xz (../shared/data absent): skipped";
    return std::nullopt;
  }
  const std::optional<fs::path> landmarks = landmarks_dev_root(error);
  if (!landmarks) {
    if (error.empty()) skip = "no landmarks-dev.tar.xz (../shared/data absent): skipped";
    return std::nullopt;
  }
  return Data{*shapes / "shapes", *landmarks / "landmarks"};
}

#define REQUIRE_RESEARCH_DATA(data)                              \
  std::string skip_, error_;                                     \
  const std::optional<Data> data = research_data(skip_, error_); \
  if (!data) {                                                   \
    ASSERT_TRUE(error_.empty()) << error_;                       \
    GTEST_SKIP() << skip_;                                       \
  }

TEST(LandmarksDev, EveryLandmarkFileMatchesItsMesh) {
  REQUIRE_RESEARCH_DATA(data);
  const std::vector<LandmarkKindRow> kinds = read_landmark_kinds(data->landmarks / "kinds.csv");
  std::map<std::string, std::string> class_of;
  std::set<std::string> class_names;
  for (const ModelClass& c : read_model_classes(data->shapes / "classes.csv")) {
    class_of[c.id] = c.cls;
    class_names.insert(c.cls);
  }
  // The classes of kinds.csv and of the articulation counts are classes.csv's, spelled alike.
  std::map<std::string, std::uint32_t> largest;  // per class, the largest landmark index listed
  std::set<std::string> tip_classes, joint_classes;
  for (const LandmarkKindRow& k : kinds) {
    EXPECT_TRUE(class_names.count(k.class_name)) << "kinds.csv:" << k.line << ": " << k.class_name;
    largest[k.class_name] = std::max(largest[k.class_name], k.landmark);
    (k.kind == LandmarkKind::tip ? tip_classes : joint_classes).insert(k.class_name);
  }
  for (const LandmarkClass& c : landmark_dev_classes()) EXPECT_TRUE(class_names.count(c.name)) << c.name;
  // The README's lists.
  EXPECT_EQ(tip_classes, (std::set<std::string>{"Human", "Airplane", "Ant", "Octopus", "Teddy", "Hand",
                                                "Plier", "Bird", "Armadillo", "Fourleg"}));
  EXPECT_EQ(joint_classes, (std::set<std::string>{"Human", "Teddy", "Hand", "Armadillo", "Fourleg"}));

  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(data->landmarks)) {
    if (e.path().extension() != ".vts") continue;
    ++files;
    const std::string id = e.path().stem().string();
    SCOPED_TRACE(e.path().string());
    const fs::path mesh_path = data->shapes / "meshes" / (id + ".off");
    ASSERT_TRUE(fs::exists(mesh_path));
    ASSERT_TRUE(class_of.count(id));
    const std::vector<VtsLandmark> vts = read_vts(e.path());
    EXPECT_TRUE(std::all_of(vts.begin(), vts.end(), [](const VtsLandmark& l) { return l.has_position; }));
    const Mesh mesh = read_mesh(mesh_path).mesh;
    EXPECT_NO_THROW(landmark_positions(vts, mesh, e.path().string()));
    const auto it = largest.find(class_of[id]);
    if (it != largest.end()) {
      EXPECT_LT(it->second, vts.size()) << class_of[id];
    }
  }
  EXPECT_EQ(files, 190u);  // every shape but the 10 of one class (Vase)
}

TEST(LandmarksDev, EvalOnOneShapeOfEachClassWithJoints) {
#ifdef REEBSHAPE_TEST_ASAN
  GTEST_SKIP() << "the pipeline over research shapes is skipped under AddressSanitizer";
#endif
  REQUIRE_RESEARCH_DATA(data);
  // The first shape of each class with joint landmarks, and of Octopus (where tip precision counts).
  std::vector<std::string> ids;
  std::set<std::string> seen;
  const std::set<std::string> wanted = {"Human", "Teddy", "Hand", "Armadillo", "Fourleg", "Octopus"};
  for (const ModelClass& c : read_model_classes(data->shapes / "classes.csv"))
    if (wanted.count(c.cls) && seen.insert(c.cls).second) ids.push_back(c.id);
  ASSERT_EQ(ids.size(), wanted.size());
  std::string list;
  for (const std::string& id : ids) list += (list.empty() ? "" : ",") + id;
  const fs::path out = fs::path(REEBSHAPE_BINARY_DIR) / "landmarks-dev-eval.json";
  const auto r = run_cli("-q eval-landmarks --meshes " + quote((data->shapes / "meshes").string()) +
                         " --landmarks " + quote(data->landmarks.string()) + " --classes " +
                         quote((data->shapes / "classes.csv").string()) + " --ids " + list + " --json " +
                         quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(read_text(out));
  ASSERT_EQ(j["shapes"].size(), ids.size());
  std::map<std::string, std::pair<std::size_t, std::size_t>> kinds;  // class -> tips, joints
  for (const LandmarkKindRow& k : read_landmark_kinds(data->landmarks / "kinds.csv"))
    ++(k.kind == LandmarkKind::tip ? kinds[k.class_name].first : kinds[k.class_name].second);
  for (const json& s : j["shapes"]) {
    SCOPED_TRACE(s["id"].get<std::string>());
    const std::string cls = s["class"];
    EXPECT_EQ(s["tips"].size(), kinds[cls].first);
    EXPECT_EQ(s["joints"].size(), kinds[cls].second);
    EXPECT_GT(s["feature_points"].size(), 2u);  // every one of these shapes has limbs
    EXPECT_GT(s["radius"].get<double>(), 0);
  }
  for (const json& c : j["classes"]) {
    const std::string cls = c["class"];
    EXPECT_EQ(c["precision_counts"].get<bool>(), cls == "Human" || cls == "Octopus") << cls;
    EXPECT_EQ(c["articulation_ratio"].is_null(), cls == "Octopus") << cls;
  }
}

}  // namespace
