// The enhanced skeleton over the 200 SHREC 2007 meshes of ../shared/data/research/shapes-dev.tar.xz
// with the default parameters of `reebshape skeleton` (feature field, persistence 0.02): it never
// fails, keeps the loops (= genus), its constrictions lie on their arcs with closed or open
// contours, joints (nodes, constrictions, junctions) and bones keep their invariants
// (support/skeleton_checks.hpp), the embedding stays inside the closed shapes, and
// the articulated classes (humans, four-legged animals, armadillos, ants) get constrictions.
// Skips when the data set is absent, and under AddressSanitizer (where it only costs time).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "reebshape/fields/feature_points.hpp"
#include "reebshape/fields/geodesic_heat.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/skeleton/skeleton.hpp"
#include "shapes_dev.hpp"
#include "support/skeleton_checks.hpp"

namespace {

namespace fs = std::filesystem;
using namespace reebshape;

TEST(ShapesDevSkeleton, DefaultsOnEveryShape) {
#ifdef REEBSHAPE_TEST_ASAN
  GTEST_SKIP() << "under AddressSanitizer the 200-mesh sweep only costs time: skipped";
#endif
  std::string error;
  const auto root = reebshape::testing::shapes_dev_root("shapes-dev-skeleton", error);
  ASSERT_TRUE(error.empty()) << error;
  if (!root) GTEST_SKIP() << "no research/shapes-dev.tar.xz (../shared/data absent): skipped";
  std::map<int, std::string> class_of;
  {
    std::ifstream in(*root / "shapes" / "classes.csv");
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      const auto comma = line.find(',');
      if (comma != std::string::npos) class_of[std::stoi(line.substr(0, comma))] = line.substr(comma + 1);
    }
  }
  ASSERT_EQ(class_of.size(), 200u);

  std::mutex mutex;
  std::vector<std::string> failures;
  std::map<std::string, std::pair<std::size_t, std::size_t>> per_class;  // shapes, constrictions
  std::size_t points = 0, inside = 0;
  std::vector<int> ids;
  for (const auto& [id, c] : class_of) ids.push_back(id);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k = next++; k < ids.size(); k = next++) {
      const int id = ids[k];
      const std::string name = std::to_string(id) + ".off";
      std::vector<std::string> local;
      std::size_t constrictions = 0, shape_points = 0, shape_inside = 0;
      try {
        const Mesh mesh = read_mesh(*root / "shapes" / "meshes" / name).mesh;
        const Topology topo = compute_topology(mesh);
        const MeshReport rep = analyze_mesh(mesh, topo);
        const HeatGeodesicSolver heat(mesh, topo);
        const ScalarField f = feature_distance_field(topo, heat, find_feature_points(mesh, topo, heat));
        const ReebGraph graph = compute_reeb_graph(mesh, topo, f);
        const ReebSimplification simple = simplify_reeb_graph(graph, f, {.persistence = 0.02});
        const EnhancedSkeleton sk = compute_enhanced_skeleton(mesh, topo, f, graph, &simple);
        if (rep.genus && simple.graph.loop_count() != *rep.genus)
          local.push_back(name + ": loops " + std::to_string(simple.graph.loop_count()) + ", genus " +
                          std::to_string(*rep.genus));
        if (const std::string e = reebshape::testing::skeleton_joint_error(sk); !e.empty())
          local.push_back(name + ": " + e);
        for (const Constriction& c : sk.constrictions) {
          const SkeletonArc& arc = sk.arcs[c.arc];
          if (!(sk.nodes[arc.from].value < c.f && c.f < sk.nodes[arc.to].value) || !(c.perimeter > 0) ||
              c.contour.size() < 3 || !(c.g < 0))
            local.push_back(name + ": a constriction off its arc, empty, or not negative");
        }
        constrictions = sk.constrictions.size();
        // On genus 0 (a contour around a handle has its centroid in the hole, outside), every
        // other point of every arc (winding numbers cost O(F) each).
        if (rep.genus && *rep.genus == 0) {
          for (const SkeletonArc& arc : sk.arcs) {
            for (std::size_t i = 0; i < arc.polyline.size(); i += 2) {
              ++shape_points;
              shape_inside += std::abs(winding_number(mesh, arc.polyline[i])) > 0.5;
            }
          }
        }
      } catch (const std::exception& e) {
        local.push_back(name + ": exception: " + e.what());
      }
      const std::lock_guard<std::mutex> lock(mutex);
      failures.insert(failures.end(), local.begin(), local.end());
      auto& [shapes, count] = per_class[class_of[id]];
      ++shapes;
      count += constrictions;
      points += shape_points;
      inside += shape_inside;
    }
  };
  const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();

  std::sort(failures.begin(), failures.end());
  std::ostringstream all;
  for (const auto& f : failures) all << "\n  " << f;
  EXPECT_TRUE(failures.empty()) << failures.size() << " failure(s):" << all.str();
  // Skeleton points inside the closed genus-0 shapes: the embedding follows the contours' centroids.
  EXPECT_GE(static_cast<double>(inside), 0.95 * static_cast<double>(points)) << inside << " of " << points;
  std::ostringstream table;
  for (const auto& [c, sc] : per_class) table << " " << c << " " << double(sc.second) / double(sc.first);
  for (const char* c : {"Human", "Fourleg", "Armadillo", "Ant"})
    EXPECT_GE(double(per_class[c].second) / double(per_class[c].first), 2.0) << c << ":" << table.str();
  std::printf("[skeleton shapes] points inside (genus 0) %zu of %zu; constrictions per shape:%s\n", inside,
              points, table.str().c_str());
}

}  // namespace
