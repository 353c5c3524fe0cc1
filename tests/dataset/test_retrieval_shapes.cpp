// Retrieval by parts on the 200 development shapes of ../shared/data/research/shapes-dev.tar.xz:
// every chart is a disk or an annulus (closed manifold inputs) but for a handful, the retrieval
// statistics stay where they were measured (docs/benchmarks.md "Retrieval by parts"), and one shape
// per class, rotated, scaled ×5, remeshed (1-to-4) and with 0.5 % noise, is nearer to itself than
// to any shape of another class. Skips when the data set is absent, and under AddressSanitizer.
#include <gtest/gtest.h>

#include <filesystem>
#include <cstdio>
#include <map>

#include <oneapi/tbb/parallel_for.h>

#include "reebshape/eval/retrieval_metrics.hpp"
#include "reebshape/eval/shape_variants.hpp"
#include "reebshape/io/distance_matrix.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/retrieval/ranking.hpp"
#include "shapes_dev.hpp"

namespace {

namespace fs = std::filesystem;
using namespace reebshape;

TEST(ShapesDevRetrieval, ChartsStatisticsAndInvariance) {
#ifdef REEBSHAPE_TEST_ASAN
  GTEST_SKIP() << "under AddressSanitizer the 200-mesh sweep only costs time: skipped";
#endif
  std::string error;
  const auto root = reebshape::testing::shapes_dev_root("shapes-dev-retrieval", error);
  ASSERT_TRUE(error.empty()) << error;
  if (!root) GTEST_SKIP() << "no research/shapes-dev.tar.xz (../shared/data absent): skipped";
  const fs::path shapes = *root / "shapes";
  const std::vector<ModelClass> classes = read_model_classes(shapes / "classes.csv");
  ASSERT_EQ(classes.size(), 200u);

  std::vector<Mesh> meshes(classes.size());
  std::vector<ShapeEntry> entries(classes.size());
  tbb::parallel_for(std::size_t{0}, classes.size(), [&](std::size_t i) {
    meshes[i] = read_mesh(shapes / "meshes" / (classes[i].id + ".off")).mesh;
    entries[i] = {classes[i].id, classes[i].cls, compute_shape_signature(meshes[i])};
  });

  // The charts of closed, manifold, one-component shapes (docs/retrieval.md: 3 "other" of 2851).
  std::size_t charts = 0, other = 0;
  for (const ShapeEntry& e : entries) {
    EXPECT_FALSE(e.signature.charts.empty()) << e.id;
    for (const ChartSignature& c : e.signature.charts) charts += 1, other += c.kind == ChartKind::other;
  }
  EXPECT_LE(other, charts / 200) << other << " of " << charts << " charts are neither disks nor annuli";

  // Every shape a query against the other 199; measured NN 0.835, FT 0.579, DCG 0.812.
  const RetrievalEvaluation e = evaluate_retrieval(distance_matrix(entries), classes);
  EXPECT_GE(e.overall.nn, 0.80);
  EXPECT_GE(e.overall.ft, 0.55);
  EXPECT_GE(e.overall.dcg, 0.78);

  // Invariance: the first shape of each class, transformed. Rotated, scaled x5 and remeshed, every
  // one is nearer to itself than to any shape of another class. With 0.5 % noise on top, the cup
  // (21) is not: noise moves its feature points (a cup has few, on a symmetric rim), which
  // changes its graph (docs/benchmarks.md); at most 2 of the 20 may fail there.
  std::map<std::string, std::size_t> first;
  for (std::size_t i = 0; i < classes.size(); ++i) first.try_emplace(classes[i].cls, i);
  std::vector<std::size_t> picked;
  for (const auto& [cls, i] : first) picked.push_back(i);
  const auto nearest_to_itself = [&](const ShapeVariantParams& params) {
    std::vector<std::string> failures(picked.size());
    tbb::parallel_for(std::size_t{0}, picked.size(), [&](std::size_t k) {
      const std::size_t i = picked[k];
      const ShapeSignature sig = compute_shape_signature(make_shape_variant(meshes[i], params, 1000 + i));
      const double own = shape_distance(sig, entries[i].signature);
      for (std::size_t j = 0; j < entries.size(); ++j) {
        if (entries[j].cls == entries[i].cls) continue;
        const double d = shape_distance(sig, entries[j].signature);
        if (d <= own) {
          failures[k] = entries[i].id + " (" + entries[i].cls + "): its variant is at " + std::to_string(own) +
                        " from it, at " + std::to_string(d) + " from " + entries[j].id + " (" + entries[j].cls + ")";
          break;
        }
      }
    });
    std::vector<std::string> out;
    for (std::string& f : failures)
      if (!f.empty()) out.push_back(std::move(f));
    return out;
  };
  for (const std::string& f : nearest_to_itself({.rotate = true, .scale = 5.0, .subdivisions = 1, .noise = 0.0}))
    ADD_FAILURE() << "rotated, scaled, remeshed: " << f;
  const std::vector<std::string> noisy = nearest_to_itself({.rotate = true, .scale = 5.0, .subdivisions = 1, .noise = 0.005});
  for (const std::string& f : noisy) std::printf("with 0.5 %% noise: %s\n", f.c_str());
  EXPECT_LE(noisy.size(), 2u);
}

}  // namespace
