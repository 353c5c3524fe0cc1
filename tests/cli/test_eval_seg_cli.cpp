// End-to-end behaviour of `reebshape eval-seg` on a tiny generated benchmark written in a scratch
// folder: the JSON's numbers against the library, missing candidates, both baselines, refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reebshape/io/element_files.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/eval/seg_metrics.hpp"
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

/// Labels by the sign pattern of the face centroid's coordinates, `k` distinct patterns.
std::vector<std::int32_t> octant_labels(const Mesh& mesh, int axes, int offset) {
  std::vector<std::int32_t> labels(mesh.face_count());
  for (std::size_t f = 0; f < labels.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) * (1.0 / 3.0);
    int l = 0;
    if (axes >= 1 && c.x > 0.1) l |= 1;
    if (axes >= 2 && c.y > -0.2) l |= 2;
    if (axes >= 3 && c.z > 0.3) l |= 4;
    labels[f] = l + offset;
  }
  return labels;
}

struct Dataset {
  fs::path root, meshes, seg, classes, candidate;
  std::vector<Mesh> mesh;                                      // models 1, 2, 3
  std::vector<std::vector<std::vector<std::int32_t>>> humans;  // per model
};

Dataset make_dataset(const std::string& name) {
  Dataset d;
  d.root = scratch_dir(name);
  d.meshes = d.root / "meshes";
  d.seg = d.root / "seg";
  d.candidate = d.root / "cand";
  d.classes = d.root / "classes.csv";
  fs::create_directories(d.meshes);
  fs::create_directories(d.candidate);
  d.mesh = {make_sphere(1), make_sphere(2), translated(make_sphere(1), Vec3{2, 0, 0})};
  d.humans = {
      {octant_labels(d.mesh[0], 1, 0), octant_labels(d.mesh[0], 2, 5)},
      {octant_labels(d.mesh[1], 1, 0), octant_labels(d.mesh[1], 2, 0), octant_labels(d.mesh[1], 3, 1)},
      {octant_labels(d.mesh[2], 2, 0)}};
  for (int m = 0; m < 3; ++m) {
    const std::string id = std::to_string(m + 1);
    write_mesh(d.meshes / (id + ".off"), d.mesh[m]);
    fs::create_directories(d.seg / id);
    for (std::size_t k = 0; k < d.humans[m].size(); ++k)
      write_face_labels(d.seg / id / (id + "_" + std::to_string(k) + ".seg"), d.humans[m][k]);
  }
  write_mesh(d.meshes / "4.off", make_sphere(0));  // a mesh without human segmentations: not a model
  write_file_atomically(d.classes, "model_id,class\n1,Ball\n2,Ball\n3,Other\n");
  // The candidate: human 0 of model 1, human 0 of model 3, nothing for model 2.
  write_face_labels(d.candidate / "1.seg", d.humans[0][0]);
  write_face_labels(d.candidate / "3.seg", d.humans[2][0]);
  return d;
}

std::string base_args(const Dataset& d) {
  return "eval-seg --meshes " + quote(d.meshes.string()) + " --human " + quote(d.seg.string()) +
         " --classes " + quote(d.classes.string());
}

const json& model_of(const json& entry, const std::string& id) {
  for (const json& m : entry["models"])
    if (m["id"] == id) return m;
  static const json none;
  ADD_FAILURE() << "no model " << id;
  return none;
}

TEST(CliEvalSeg, ScoresCandidateAndBaselines) {
  const Dataset d = make_dataset("eval-seg");
  const fs::path out = d.root / "r.json";
  const auto r =
      run_cli("-q " + base_args(d) + " --candidate " + quote(d.candidate.string()) +
              " --name mine --baseline human --baseline one-segment --jobs 2 -o " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("mean of classes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missing: 1 model(s)"), std::string::npos) << r.out;
  const json j = json::parse(read_text(out));
  EXPECT_EQ(j["format"], "reebshape.eval-seg/1");
  EXPECT_EQ(j["models"], 3);
  ASSERT_EQ(j["entries"].size(), 3u);
  const json& mine = j["entries"][0];
  EXPECT_EQ(mine["name"], "mine");
  EXPECT_EQ(mine["kind"], "candidate");

  // Model 3 has one human and the candidate is that human: every score 0.
  const json& m3 = model_of(mine, "3");
  EXPECT_EQ(m3["status"], "scored");
  for (const char* key :
       {"rand_index_error", "gce", "lce", "hamming", "hamming_rm", "hamming_rf", "cut_discrepancy"})
    EXPECT_EQ(m3[key].get<double>(), 0.0) << key;
  EXPECT_EQ(m3["segments"].get<double>(), static_cast<double>(count_segments(d.humans[2][0])));
  EXPECT_GE(m3["segments"].get<double>(), 2.0);

  // Model 1: the mean of 0 (against itself) and its score against the other human.
  const Topology t1 = compute_topology(d.mesh[0]);
  const SegmentationScores s = score_segmentation(d.mesh[0], t1, d.humans[0][0], d.humans[0][1], {});
  const json& m1 = model_of(mine, "1");
  EXPECT_NEAR(m1["rand_index_error"].get<double>(), s.rand_index_error / 2, 1e-12);
  EXPECT_NEAR(m1["gce"].get<double>(), s.gce / 2, 1e-12);
  EXPECT_NEAR(m1["hamming_rm"].get<double>(), s.hamming_rm / 2, 1e-12);
  EXPECT_NEAR(m1["cut_discrepancy"].get<double>(), s.cut_discrepancy / 2, 1e-12);
  EXPECT_EQ(model_of(mine, "2")["status"], "missing");

  const json& overall = mine["overall"]["mean_of_models"];
  EXPECT_EQ(overall["models"], 2);
  EXPECT_EQ(overall["missing"], 1);
  EXPECT_NEAR(overall["rand_index_error"].get<double>(), s.rand_index_error / 4, 1e-12);
  // Classes: Ball holds model 1 (2 missing), Other model 3; the class mean weighs both alike.
  const json& by_class = mine["overall"]["mean_of_classes"];
  EXPECT_NEAR(by_class["rand_index_error"].get<double>(), s.rand_index_error / 4, 1e-12);
  ASSERT_EQ(mine["classes"].size(), 2u);
  EXPECT_EQ(mine["classes"][0]["class"], "Ball");
  EXPECT_EQ(mine["classes"][0]["missing"], 1);

  // Human leave-one-out: model 1 has two humans, each scored against the other.
  const json& human = j["entries"][1];
  EXPECT_EQ(human["kind"], "human");
  const json& h1 = model_of(human, "1");
  EXPECT_NEAR(h1["rand_index_error"].get<double>(), s.rand_index_error, 1e-12);
  EXPECT_NEAR(h1["hamming_rm"].get<double>(), 0.5 * (s.hamming_rm + s.hamming_rf), 1e-12);
  EXPECT_EQ(model_of(human, "3")["status"], "missing");  // one human only

  // One segment: against model 2's three humans; CD undefined for every pair.
  const json& one = j["entries"][2];
  const Topology t2 = compute_topology(d.mesh[1]);
  const std::vector<std::int32_t> zeros(d.mesh[1].face_count(), 0);
  const AveragedScores a = score_against_references(d.mesh[1], t2, zeros, d.humans[1], {});
  const json& o2 = model_of(one, "2");
  EXPECT_NEAR(o2["rand_index_error"].get<double>(), a.mean.rand_index_error, 1e-12);
  EXPECT_NEAR(o2["hamming_rf"].get<double>(), a.mean.hamming_rf, 1e-12);
  EXPECT_EQ(o2["hamming_rm"].get<double>(), 0.0);
  EXPECT_EQ(o2["gce"].get<double>(), 0.0);
  EXPECT_TRUE(o2["cut_discrepancy"].is_null());
  EXPECT_EQ(o2["cd_undefined_pairs"], 3);
  EXPECT_EQ(one["overall"]["mean_of_models"]["cd_undefined_models"], 3);
  EXPECT_EQ(one["overall"]["mean_of_models"]["segments"], 1.0);
}

TEST(CliEvalSeg, BadInputIsOneLineAndExitTwo) {
  const Dataset d = make_dataset("eval-seg-bad");
  const fs::path out = d.root / "r.json";
  // A label that is not an integer, on line 5.
  std::string text;
  for (int i = 0; i < 80; ++i) text += i == 4 ? "x\n" : "0\n";
  write_file_atomically(d.candidate / "1.seg", text);
  auto r =
      run_cli(base_args(d) + " --candidate " + quote(d.candidate.string()) + " -o " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("1.seg:5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));

  // Too few labels.
  write_file_atomically(d.candidate / "1.seg", "0\n1\n");
  r = run_cli(base_args(d) + " --candidate " + quote(d.candidate.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("1.seg: has 2 labels, expected 80"), std::string::npos) << r.err;

  // A bad human file.
  write_file_atomically(d.seg / "2" / "2_1.seg", "0\n");
  r = run_cli(base_args(d) + " --baseline human");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("2_1.seg"), std::string::npos) << r.err;

  // A missing folder, a bad classes line, nothing to score.
  r = run_cli(base_args(d) + " --candidate " + quote((d.root / "nope").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope: not a folder"), std::string::npos) << r.err;
  write_file_atomically(d.classes, "model_id,class\n1,Ball\nbroken\n");
  r = run_cli(base_args(d) + " --baseline one-segment");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("classes.csv:3"), std::string::npos) << r.err;
  r = run_cli("eval-seg --meshes " + quote(d.meshes.string()) + " --human " + quote(d.seg.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
}

}  // namespace
