// `reebshape generate` of the shapes of known geometry for the skeleton: the capsule hand and the
// four-legged animal (closed, genus 0, the documented size), and --faces.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"

namespace {

using nlohmann::json;
using reebshape::testing::quote;
using reebshape::testing::run_cli;
using reebshape::testing::scratch_dir;

json generate_and_inspect(const std::string& kind_and_options, const std::string& file) {
  const auto dir = scratch_dir("generate");
  const std::string path = (dir / file).string();
  const auto g = run_cli("generate " + kind_and_options + " -o " + quote(path));
  EXPECT_EQ(g.exit_code, 0) << g.err;
  const auto r = run_cli("info --json " + quote(path));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json::parse(r.out);
}

void expect_closed_sphere(const json& j) {
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundary_loops"], 0);
  EXPECT_EQ(j["non_manifold_edges"], 0);
  EXPECT_EQ(j["non_manifold_vertices"], 0);
  EXPECT_EQ(j["orientable"], true);
  EXPECT_GT(j["volume"].get<double>(), 0);
}

TEST(CliGenerate, FourLeggedIsOneClosedPieceOfTheDocumentedSize) {
  const json j = generate_and_inspect("fourleg", "fourleg.off");
  expect_closed_sphere(j);
  const double faces = j["faces"].get<double>();
  EXPECT_GT(faces, 50000);  // 60k by default
  EXPECT_LT(faces, 70000);
  // part_shapes.hpp: about [-1.65, 1.56] x [-0.48, 0.48] x [-1.33, 0.84].
  const double lo[3] = {-1.65, -0.48, -1.33}, hi[3] = {1.56, 0.48, 0.84};
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(j["bbox"]["min"][a].get<double>(), lo[a], 0.04) << a;
    EXPECT_NEAR(j["bbox"]["max"][a].get<double>(), hi[a], 0.04) << a;
  }
}

TEST(CliGenerate, FacesSetsTheSizeOfTheFourLeggedAndTheHand) {
  for (const auto& [kind, target] : {std::pair{"fourleg", 15000.0}, std::pair{"hand", 12000.0}}) {
    SCOPED_TRACE(kind);
    const json j =
        generate_and_inspect(std::string(kind) + " --faces " + std::to_string(int(target)), "s.ply");
    expect_closed_sphere(j);
    EXPECT_NEAR(j["faces"].get<double>(), target, 0.25 * target);
  }
}

TEST(CliGenerate, TooFewFacesIsBadInput) {
  const auto dir = scratch_dir("generate-bad");
  // The fewest faces each allows (grid cell 0.1) still works; fewer is exit code 2.
  for (const char* ok : {"fourleg --faces 8000", "hand --faces 6000"})
    EXPECT_EQ(run_cli(std::string("generate ") + ok + " -o " + quote((dir / "s.off").string())).exit_code, 0)
        << ok;
  for (const char* bad : {"fourleg --faces 100", "fourleg --faces 7000", "hand --faces 2000"}) {
    const auto r = run_cli(std::string("generate ") + bad + " -o " + quote((dir / "s.off").string()));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--faces"), std::string::npos) << bad << ": " << r.err;
  }
}

}  // namespace
