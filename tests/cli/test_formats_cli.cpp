// The CLI's JSON files read by the library's readers (json_readers.hpp) and written back byte for
// byte; its .vtp meshes (reeb --vtk-mesh, segment --vtk) hold one value per vertex or face.
// (The schemas are checked on the same kind of files by tests/formats/test_schemas.py.)
#include <gtest/gtest.h>

#include <string>

#include "reebshape/io/json_formats.hpp"
#include "reebshape/io/json_readers.hpp"
#include "support/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using reebshape::testing::quote;
using reebshape::testing::read_text;
using reebshape::testing::run_cli;
using reebshape::testing::scratch_dir;

void cli_ok(const std::string& args) {
  const auto r = run_cli("-q " + args);
  ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.err;
}

std::string count_attribute(const std::string& vtp, const std::string& name) {
  const std::string key = name + "=\"";
  const auto at = vtp.find(key);
  if (at == std::string::npos) return "";
  const auto begin = at + key.size();
  return vtp.substr(begin, vtp.find('"', begin) - begin);
}

TEST(FormatsCli, FilesReadBackAndWriteBackByteForByte) {
  const fs::path dir = scratch_dir("formats-cli");
  const std::string necked = quote((dir / "necked.off").string());
  const std::string parts = quote((dir / "components.off").string());
  cli_ok("generate necked-capsule --resolution 6 -o " + necked);
  cli_ok("generate components --resolution 6 -o " + parts);
  const auto path = [&](const char* name) { return dir / name; };
  const auto q = [&](const char* name) { return quote(path(name).string()); };
  cli_ok("reeb " + parts + " --simplify 0.02 --weld 1e-9 -o " + q("g.json") + " --vtk-mesh " + q("g.vtp"));
  cli_ok("reeb " + parts + " --field dijkstra --sources 0 -o " + q("inf.json"));
  cli_ok("skeleton " + necked + " --check-inside -o " + q("s.json"));
  cli_ok("segment " + necked + " --segments 3 -o " + q("l.seg") + " --hierarchy " + q("h.json") + " --vtk " +
         q("h.vtp"));

  for (const char* name : {"g.json", "inf.json"}) {
    SCOPED_TRACE(name);
    const std::string text = read_text(path(name));
    const reebshape::ReebGraphDocument d = reebshape::read_reeb_graph_document(path(name));
    EXPECT_EQ(reebshape::json_text(reebshape::to_json(d)), text);
    EXPECT_EQ(d.components, 3u);
    EXPECT_GE(d.loops, 1);  // the torus of `components` (the cylinder may add one)
  }
  const std::string s_text = read_text(path("s.json"));
  const reebshape::SkeletonDocument s = reebshape::read_skeleton_document(path("s.json"));
  EXPECT_EQ(reebshape::json_text(reebshape::to_json(s)), s_text);
  EXPECT_GE(s.constrictions.size(), 1u);
  EXPECT_TRUE(s.inside.has_value());
  const std::string h_text = read_text(path("h.json"));
  const reebshape::SegmentationDocument h = reebshape::read_segmentation_document(path("h.json"));
  EXPECT_EQ(reebshape::json_text(reebshape::to_json(h)), h_text);
  EXPECT_EQ(h.requested_segments, 3u);

  const reebshape::ReebGraphDocument g = reebshape::read_reeb_graph_document(path("g.json"));
  const std::string g_vtp = read_text(path("g.vtp"));
  EXPECT_EQ(count_attribute(g_vtp, "NumberOfPoints"), std::to_string(g.mesh.vertices));
  EXPECT_EQ(count_attribute(g_vtp, "NumberOfPolys"), std::to_string(g.mesh.faces));
  EXPECT_NE(g_vtp.find("<PointData Scalars=\"f\">"), std::string::npos);
  EXPECT_NE(g_vtp.find("Name=\"arc\""), std::string::npos);
  const std::string h_vtp = read_text(path("h.vtp"));
  EXPECT_EQ(count_attribute(h_vtp, "NumberOfPolys"), std::to_string(h.mesh_faces));
  EXPECT_NE(h_vtp.find("<CellData Scalars=\"segment\">"), std::string::npos);
  for (std::size_t l = 0; l < h.levels.size(); ++l)
    EXPECT_NE(h_vtp.find("Name=\"level_" + std::to_string(l) + "\""), std::string::npos) << l;
}

}  // namespace
