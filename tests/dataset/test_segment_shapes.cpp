// The segmentation over the 190 models of ../shared/data/research/shapes-dev.tar.xz that have the
// Princeton benchmark's human segmentations, with the defaults of `reebshape segment`: it never
// fails, every level is a nested partition of the faces, and against the people its Rand Index
// error stays where it was measured (docs/benchmarks.md: 0.208 over the classes; people 0.109,
// reproduced here too). Skips when the data set is absent, and under AddressSanitizer.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "reebshape/fields/feature_points.hpp"
#include "reebshape/fields/geodesic_heat.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/eval/seg_metrics.hpp"
#include "reebshape/segment/segmentation.hpp"
#include "shapes_dev.hpp"

namespace {

namespace fs = std::filesystem;
using namespace reebshape;

TEST(ShapesDevSegment, DefaultsAgainstThePeople) {
#ifdef REEBSHAPE_TEST_ASAN
  GTEST_SKIP() << "under AddressSanitizer the 190-mesh sweep only costs time: skipped";
#endif
  std::string error;
  const auto root = reebshape::testing::shapes_dev_root("shapes-dev-segment", error);
  ASSERT_TRUE(error.empty()) << error;
  if (!root) GTEST_SKIP() << "no research/shapes-dev.tar.xz (../shared/data absent): skipped";
  const fs::path shapes = *root / "shapes";
  std::map<int, std::string> class_of;
  {
    std::ifstream in(shapes / "classes.csv");
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      const auto comma = line.find(',');
      if (comma != std::string::npos) class_of[std::stoi(line.substr(0, comma))] = line.substr(comma + 1);
    }
  }
  std::vector<int> ids;
  for (const auto& entry : fs::directory_iterator(shapes / "seg"))
    ids.push_back(std::stoi(entry.path().filename()));
  std::sort(ids.begin(), ids.end());
  ASSERT_EQ(ids.size(), 190u);

  std::mutex mutex;
  std::vector<std::string> failures;
  std::map<std::string, std::vector<double>> ours, people;  // per class: per model RI error
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k = next++; k < ids.size(); k = next++) {
      const int id = ids[k];
      const std::string name = std::to_string(id) + ".off";
      try {
        const Mesh mesh = read_mesh(shapes / "meshes" / name).mesh;
        const Topology topo = compute_topology(mesh);
        const HeatGeodesicSolver heat(mesh, topo);
        const ScalarField f = feature_distance_field(topo, heat, find_feature_points(mesh, topo, heat));
        const ReebGraph graph = compute_reeb_graph(mesh, topo, f);
        const ReebSimplification simple = simplify_reeb_graph(graph, f, {.persistence = 0.02});
        const EnhancedSkeleton sk = compute_enhanced_skeleton(mesh, topo, f, graph, &simple);
        const Segmentation s = segment_mesh(mesh, topo, f, graph, &simple, sk);
        std::string problem;
        for (std::size_t l = 1; l < s.levels.size(); ++l) {
          std::map<std::int32_t, std::int32_t> up;
          for (std::size_t t = 0; t < mesh.face_count(); ++t) {
            const auto [it, fresh] = up.try_emplace(s.levels[l].face_label[t], s.levels[l - 1].face_label[t]);
            if (!fresh && it->second != s.levels[l - 1].face_label[t]) problem = "levels do not nest";
          }
          if (up.size() != s.levels[l].segments.size()) problem = "segment count differs from the labels'";
        }
        std::vector<std::vector<std::int32_t>> humans;
        for (const auto& entry : fs::directory_iterator(shapes / "seg" / std::to_string(id)))
          humans.push_back(read_face_labels(entry.path(), mesh.face_count()));
        const AveragedScores mine = score_against_references(mesh, topo, s.levels[3].face_label, humans, {});
        const AveragedScores them = human_baseline(mesh, topo, humans, {});
        const std::lock_guard lock(mutex);
        if (!problem.empty()) failures.push_back(name + ": " + problem);
        ours[class_of[id]].push_back(mine.mean.rand_index_error);
        people[class_of[id]].push_back(them.mean.rand_index_error);
      } catch (const std::exception& e) {
        const std::lock_guard lock(mutex);
        failures.push_back(name + ": " + e.what());
      }
    }
  };
  const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  std::ostringstream all;
  for (const std::string& f : failures) all << "\n  " << f;
  EXPECT_TRUE(failures.empty()) << failures.size() << " failure(s):" << all.str();

  const auto mean_of_classes = [](const std::map<std::string, std::vector<double>>& per_class) {
    double sum = 0;
    for (const auto& [c, v] : per_class) {
      double m = 0;
      for (const double x : v) m += x;
      sum += m / static_cast<double>(v.size());
    }
    return sum / static_cast<double>(per_class.size());
  };
  const double mine = mean_of_classes(ours), theirs = mean_of_classes(people);
  // People: the paper's ~0.10 (0.109 on these 190 models). Ours: 0.161 measured (0.208 without
  // the crease cuts); a regression guard.
  EXPECT_NEAR(theirs, 0.109, 0.005);
  EXPECT_LT(mine, 0.17);
  // Mechanical parts are cut at their concave creases (0.377 without the crease cuts).
  {
    std::map<std::string, std::vector<double>> one{{"Mech", ours["Mech"]}};
    EXPECT_LT(mean_of_classes(one), 0.2);
  }
  // The articulated classes where the method works: within 0.06 of the people.
  for (const char* c : {"Octopus", "Ant", "Glasses", "Plier"}) {
    std::map<std::string, std::vector<double>> one{{c, ours[c]}}, them{{c, people[c]}};
    EXPECT_LT(mean_of_classes(one), mean_of_classes(them) + 0.06) << c;
  }
  std::printf("[ShapesDevSegment] Rand Index error over the 19 classes: reebshape %.3f, people %.3f\n", mine,
              theirs);
}

}  // namespace
