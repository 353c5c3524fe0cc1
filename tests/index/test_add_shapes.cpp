// add_meshes on real files: added, unchanged (same bytes: nothing recomputed), updated (changed
// bytes), a new class for an unchanged file, bad files skipped with one line, ids that clash;
// and queries against the library (by id: the shape itself excluded; by file).
#include <gtest/gtest.h>

#include <fstream>

#include "index_test_util.hpp"
#include "reebshape/index/add_shapes.hpp"
#include "reebshape/index/library_query.hpp"
#include "reebshape/index/signature_blob.hpp"
#include "reebshape/io/write_mesh.hpp"

namespace reebshape::test {
namespace {

std::vector<MeshToAdd> write_shapes(const TempDir& dir, int n, const std::string& cls = "") {
  std::vector<MeshToAdd> out;
  for (int k = 0; k < n; ++k) {
    const fs::path p = dir / ("shape" + std::to_string(k) + ".off");
    write_mesh(p, small_shape(k));
    out.push_back({p, cls.empty() ? std::nullopt : std::optional<std::string>(cls)});
  }
  return out;
}

TEST(AddMeshes, AddedUnchangedUpdatedFailed) {
  TempDir dir;
  ShapeLibrary lib = open_library(dir / "lib.db", OpenMode::create);
  std::vector<MeshToAdd> meshes = write_shapes(dir, 4, "thing");
  AddParams params;
  params.jobs = 2;
  params.batch = 3;
  std::vector<std::size_t> seen;
  const AddSummary first = add_meshes(lib, meshes, params, [&](const AddOutcome&, std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 4u);
    seen.push_back(done);
  });
  EXPECT_EQ(seen, (std::vector<std::size_t>{1, 2, 3, 4}));
  EXPECT_EQ(first.added, 4u);
  EXPECT_EQ(first.failed, 0u);
  EXPECT_EQ(first.transactions, 2u);  // 3 + 1
  ASSERT_EQ(first.outcomes.size(), 4u);
  EXPECT_EQ(first.outcomes[2].id, "shape2");  // input order
  EXPECT_TRUE(fs::path(first.outcomes[2].path).is_absolute());
  ASSERT_EQ(lib.size(), 4u);
  const ShapeRecord r0 = lib.find("shape0").value();
  EXPECT_EQ(r0.cls, "thing");
  EXPECT_EQ(r0.content_hash, file_content_hash(meshes[0].path));
  EXPECT_EQ(r0.faces, small_shape(0).face_count());
  EXPECT_GT(r0.charts, 0u);
  EXPECT_GT(r0.seconds, 0.0);
  // The stored signature is the one computed from the file.
  EXPECT_EQ(encode_signature(lib.load_signatures(std::vector<std::string>{"shape1"})[0].signature),
            encode_signature(compute_shape_signature(small_shape(1))));

  // Same files again: nothing recomputed, nothing written.
  const AddSummary again = add_meshes(lib, meshes, params);
  EXPECT_EQ(again.unchanged, 4u);
  EXPECT_EQ(again.transactions, 0u);
  EXPECT_EQ(lib.find("shape0")->added, r0.added);

  // One file changed, one reclassified, one bad file among them, one listed twice.
  write_mesh(meshes[1].path, small_shape(7));
  meshes[1].cls.reset();
  meshes[2].cls = "other";
  const fs::path bad = dir / "broken.off";
  std::ofstream(bad) << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  const fs::path missing = dir / "missing.off";
  meshes.push_back({bad, std::nullopt});
  meshes.push_back({missing, std::nullopt});
  const MeshToAdd twice = meshes[0];
  meshes.push_back(twice);
  const AddSummary third = add_meshes(lib, meshes, params);
  ASSERT_EQ(third.outcomes.size(), 6u);
  EXPECT_EQ(third.outcomes[0].status, AddStatus::unchanged);
  EXPECT_EQ(third.outcomes[1].status, AddStatus::updated);
  EXPECT_EQ(third.outcomes[2].status, AddStatus::unchanged);
  EXPECT_TRUE(third.outcomes[2].record_changed);
  for (const std::size_t k : {4u, 5u}) {
    const AddOutcome& o = third.outcomes[k];
    EXPECT_EQ(o.status, AddStatus::failed);
    EXPECT_TRUE(o.input_error);
    EXPECT_EQ(o.message.find('\n'), std::string::npos) << o.message;
    EXPECT_TRUE(o.message.starts_with(meshes[k].path.string())) << o.message;
  }
  EXPECT_EQ(third.updated, 1u);
  EXPECT_EQ(third.unchanged, 3u);
  EXPECT_EQ(third.failed, 2u);
  EXPECT_EQ(lib.size(), 4u);
  EXPECT_EQ(lib.find("shape2")->cls, "other");
  EXPECT_EQ(lib.find("shape1")->content_hash, file_content_hash(meshes[1].path));
  EXPECT_EQ(lib.find("shape1")->cls, "thing");  // kept: no class given this time
  EXPECT_EQ(encode_signature(lib.load_signatures(std::vector<std::string>{"shape1"})[0].signature),
            encode_signature(compute_shape_signature(small_shape(7))));
}

TEST(AddMeshes, SameIdFromTwoFilesIsRefusedUpFront) {
  TempDir dir;
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  write_mesh(dir / "a/x.off", small_shape(0));
  write_mesh(dir / "b/x.ply", small_shape(1));
  ShapeLibrary lib = open_library(dir / "lib.db", OpenMode::create);
  const std::vector<MeshToAdd> meshes = {{dir / "a/x.off", {}}, {dir / "b/x.ply", {}}};
  expect_input_error([&] { add_meshes(lib, meshes); }, {"the same id \"x\""});
  EXPECT_EQ(lib.size(), 0u);
}

TEST(AddMeshes, ResultsDoNotDependOnJobsOrBatch) {
  TempDir dir;
  const std::vector<MeshToAdd> meshes = write_shapes(dir, 3);
  std::vector<std::vector<std::uint8_t>> blobs[2];
  for (int run = 0; run < 2; ++run) {
    ShapeLibrary lib = open_library(dir / ("lib" + std::to_string(run) + ".db"), OpenMode::create);
    AddParams p;
    p.jobs = run == 0 ? 1 : 3;
    p.batch = run == 0 ? 1 : 100;
    const AddSummary s = add_meshes(lib, meshes, p);
    EXPECT_EQ(s.transactions, run == 0 ? 3u : 1u);
    for (const ShapeEntry& e : lib.load_signatures()) blobs[run].push_back(encode_signature(e.signature));
  }
  EXPECT_EQ(blobs[0], blobs[1]);
}

TEST(LibraryQuery, ByIdExcludesItselfByFileDoesNot) {
  TempDir dir;
  ShapeLibrary lib = open_library(dir / "lib.db", OpenMode::create);
  const std::vector<MeshToAdd> meshes = write_shapes(dir, 4);
  add_meshes(lib, meshes);

  RankParams params;
  params.top = 10;
  const QueryResult by_id = query_library(lib, query_from_library(lib, "shape3"), params);
  EXPECT_TRUE(by_id.query.in_library);
  EXPECT_EQ(by_id.candidates, 3u);
  ASSERT_EQ(by_id.hits.size(), 3u);
  for (const QueryHit& h : by_id.hits) EXPECT_NE(h.id, "shape3");
  for (std::size_t k = 1; k < by_id.hits.size(); ++k) EXPECT_LE(by_id.hits[k - 1].distance, by_id.hits[k].distance);
  EXPECT_FALSE(by_id.hits[0].pairs.empty());
  EXPECT_EQ(by_id.hits[0].path, lib.find(by_id.hits[0].id)->path);
  expect_input_error([&] { query_from_library(lib, "nope"); }, {"no shape nope"});

  const QueryResult by_file = query_library(lib, query_from_mesh(lib, meshes[3].path), params);
  EXPECT_FALSE(by_file.query.in_library);
  ASSERT_EQ(by_file.hits.size(), 4u);
  EXPECT_EQ(by_file.hits[0].id, "shape3");
  EXPECT_NEAR(by_file.hits[0].distance, 0.0, 1e-12);

  // A prefilter of 2 matches 2 of the 3 others exactly; the nearest by D2 are kept.
  params.prefilter = 2;
  const QueryResult pre = query_library(lib, query_from_library(lib, "shape3"), params);
  EXPECT_EQ(pre.candidates, 3u);
  EXPECT_EQ(pre.matched, 2u);
  EXPECT_EQ(pre.hits.size(), 2u);
}

}  // namespace
}  // namespace reebshape::test
