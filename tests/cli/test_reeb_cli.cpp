// End-to-end behaviour of `reebshape reeb`: the graph's topology on surfaces of known genus, every
// output (JSON, .seg labels, PNG, Graphviz, VTK), field files, simplification and refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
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

std::string generated(const fs::path& dir, const std::string& kind_and_options, const std::string& name) {
  const std::string path = (dir / name).string();
  const auto r = run_cli("generate " + kind_and_options + " -o " + quote(path));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return path;
}

/// Runs `reeb MESH ARGS -o graph.json` and returns the JSON.
json reeb_json(const fs::path& dir, const std::string& mesh, const std::string& args) {
  const std::string out = (dir / "graph.json").string();
  fs::remove(out);
  const auto r = run_cli("-q reeb " + quote(mesh) + " " + args + " -o " + quote(out));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "--quiet prints nothing: " << r.out;
  if (r.exit_code != 0) return json::object();
  return json::parse(read_text(out));
}

std::vector<double> read_values(const fs::path& p) {
  std::vector<double> v;
  std::ifstream in(p);
  for (double x; in >> x;) v.push_back(x);
  return v;
}

void write_values(const fs::path& p, const std::vector<double>& v) {
  std::ofstream out(p);
  out.precision(17);
  for (double x : v) out << x << "\n";
}

TEST(CliReeb, TorusHeightHasOneLoop) {
  const auto dir = scratch_dir("reeb-torus");
  for (const char* axis : {"x", "y", "z", "1,2,3"}) {
    SCOPED_TRACE(axis);
    const json j = reeb_json(dir, source_path("data/torus/torus.obj").string(),
                             std::string("--field height --axis ") + quote(axis));
    EXPECT_EQ(j["loops"], 1);
    EXPECT_EQ(j["components"], 1);
    EXPECT_EQ(j["arcs"].size() - j["nodes"].size() + 1, 1u);
  }
  const std::string torus = generated(dir, "torus --resolution 12", "torus.off");
  EXPECT_EQ(reeb_json(dir, torus, "--field height --axis x")["loops"], 1);
  EXPECT_EQ(reeb_json(dir, torus, "--field geodesic --sources 5")["loops"], 1);
}

TEST(CliReeb, LoopsEqualTheGenus) {
  const auto dir = scratch_dir("reeb-genus");
  for (int genus : {2, 3}) {
    SCOPED_TRACE(genus);
    const std::string mesh =
        generated(dir, "genus --genus " + std::to_string(genus) + " --resolution 3", "g.off");
    for (const char* field : {"--field height --axis x", "--field height --axis 0.3,1,0.2",
                              "--field features", "--field integral --base-vertices 20"}) {
      SCOPED_TRACE(field);
      const json j = reeb_json(dir, mesh, field);
      EXPECT_EQ(j["loops"], genus);
      // Every loop needs a split and a join.
      const json& cp = j["critical_points"];
      EXPECT_GE(cp["saddles"].get<int>(), 2 * genus);
      EXPECT_EQ(cp["saddles"].get<int>() - cp["minima"].get<int>() - cp["maxima"].get<int>(), 2 * genus - 2)
          << "Euler: #min - #saddles + #max = 2 - 2g";
    }
  }
  // The bundled skull has genus 2.
  const json skull =
      reeb_json(dir, source_path("data/skull/skull_low_resolution.obj").string(), "--field features");
  EXPECT_EQ(skull["loops"], 2);
}

TEST(CliReeb, FeatureFieldMinimaAreTheFeaturePoints) {
  const auto dir = scratch_dir("reeb-features");
  for (const char* mesh : {"data/human/human_man.obj", "data/hand/hand_closed.obj"}) {
    SCOPED_TRACE(mesh);
    const json j = reeb_json(dir, source_path(mesh).string(), "--field features");
    const std::size_t features = j["field"]["feature_points"].size();
    EXPECT_GE(features, 5u);
    EXPECT_EQ(j["critical_points"]["minima"], features);
    std::size_t minima = 0;
    for (const json& n : j["nodes"]) minima += n["type"] == "minimum";
    EXPECT_EQ(minima, features);
    EXPECT_EQ(j["loops"], 0) << "genus 0";
    // Simplified by persistence, the graph keeps one leaf per extremity.
    const json s = reeb_json(dir, source_path(mesh).string(), "--field features --simplify 0.1");
    EXPECT_LT(s["nodes"].size(), j["nodes"].size());
    minima = 0;
    for (const json& n : s["nodes"]) minima += n["type"] == "minimum";
    EXPECT_EQ(minima, features);
  }
}

TEST(CliReeb, JsonHasEveryDocumentedKey) {
  const auto dir = scratch_dir("reeb-keys");
  const json j = reeb_json(dir, source_path("data/hand/hand_lowres.obj").string(),
                           "--field features --simplify 0.02 --simplify-loops");
  for (const char* key : {"format", "mesh", "field", "nodes", "arcs", "loops", "components",
                          "critical_points", "simplification", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["format"], "reebshape.reebgraph/1");
  EXPECT_EQ(j["mesh"]["file"], source_path("data/hand/hand_lowres.obj").string());
  EXPECT_EQ(j["field"]["name"], "features");
  for (const char* key : {"neighbourhood", "tolerance", "merge", "refine"})
    EXPECT_TRUE(j["field"]["parameters"].contains(key)) << key;
  ASSERT_FALSE(j["nodes"].empty());
  for (const json& n : j["nodes"]) {
    for (const char* key : {"id", "vertex", "value", "type", "position"}) EXPECT_TRUE(n.contains(key)) << key;
    EXPECT_EQ(n["position"].size(), 3u);
  }
  ASSERT_FALSE(j["arcs"].empty());
  double area = 0;
  std::size_t vertices = 0;
  for (const json& a : j["arcs"]) {
    for (const char* key : {"id", "from", "to", "vertex_count", "area"}) EXPECT_TRUE(a.contains(key)) << key;
    EXPECT_LT(a["from"].get<std::size_t>(), j["nodes"].size());
    EXPECT_LT(a["to"].get<std::size_t>(), j["nodes"].size());
    EXPECT_LE(j["nodes"][a["from"].get<std::size_t>()]["value"].get<double>(),
              j["nodes"][a["to"].get<std::size_t>()]["value"].get<double>());
    area += a["area"].get<double>();
    vertices += a["vertex_count"].get<std::size_t>();
  }
  EXPECT_GT(area, 0);
  // Every vertex is a node or on exactly one arc.
  EXPECT_EQ(vertices + j["nodes"].size(), j["mesh"]["vertices"].get<std::size_t>());
  for (const char* key : {"minima", "maxima", "saddles", "boundary", "non_manifold"})
    EXPECT_TRUE(j["critical_points"].contains(key)) << key;
  EXPECT_GT(j["critical_points"]["boundary"].get<int>(), 0) << "hand_lowres has a boundary loop";
  for (const char* key : {"parameters", "removed_branches", "removed_loops"})
    EXPECT_TRUE(j["simplification"].contains(key)) << key;
  for (const char* key : {"field", "reeb", "simplify"}) EXPECT_TRUE(j["seconds"][key].is_number()) << key;

  const json plain = reeb_json(dir, source_path("data/hand/hand_lowres.obj").string(), "--field height");
  EXPECT_FALSE(plain.contains("simplification"));
  EXPECT_EQ(plain["field"]["parameters"]["axis"], json({0.0, 1.0, 0.0}));
}

TEST(CliReeb, EveryOutputFile) {
  const auto dir = scratch_dir("reeb-outputs");
  const std::string mesh = source_path("data/human/human_man.obj").string();
  const fs::path js = dir / "g.json", png = dir / "g.png", dot = dir / "g.dot", vtk = dir / "g.vtk",
                 seg = dir / "g.seg";
  const auto r =
      run_cli("-v reeb " + quote(mesh) + " --field features -o " + quote(js.string()) + " --png " +
              quote(png.string()) + " --dot " + quote(dot.string()) + " --vtk " + quote(vtk.string()) +
              " --labels " + quote(seg.string()) + " --size 320x240 --view front");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("reeb graph:"), std::string::npos) << "-v logs the steps: " << r.err;
  EXPECT_NE(r.out.find("arcs"), std::string::npos) << "a summary on stdout: " << r.out;
  const json j = json::parse(read_text(js));
  const std::size_t nodes = j["nodes"].size(), arcs = j["arcs"].size();

  // One arc id per face (human_man is all triangles), each a valid arc.
  const std::string labels = read_text(seg);
  EXPECT_EQ(count_lines(labels), j["mesh"]["faces"].get<std::size_t>());
  std::istringstream in(labels);
  for (long long l; in >> l;) {
    ASSERT_GE(l, -1);
    ASSERT_LT(l, static_cast<long long>(arcs));
  }

  const std::string p = read_text(png);
  ASSERT_GT(p.size(), 8u);
  EXPECT_EQ(p.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

  // Graphviz: one statement per node and per arc.
  const std::string d = read_text(dot);
  EXPECT_EQ(d.rfind("digraph", 0), 0u);
  std::size_t dot_nodes = 0, dot_arcs = 0;
  std::istringstream din(d);
  for (std::string line; std::getline(din, line);) {
    if (line.find(" -> ") != std::string::npos) {
      ++dot_arcs;
    } else if (line.rfind("  n", 0) == 0 && line.find("[label=") != std::string::npos) {
      ++dot_nodes;
    }
  }
  EXPECT_EQ(dot_nodes, nodes);
  EXPECT_EQ(dot_arcs, arcs);

  // Legacy VTK: the points (nodes first), one polyline per arc from node to node, point data.
  std::istringstream vin(read_text(vtk));
  std::string line;
  std::getline(vin, line);
  EXPECT_EQ(line.rfind("# vtk DataFile Version", 0), 0u);
  std::getline(vin, line);
  std::getline(vin, line);
  EXPECT_EQ(line, "ASCII");
  std::getline(vin, line);
  EXPECT_EQ(line, "DATASET POLYDATA");
  std::string word, type;
  std::size_t points = 0;
  vin >> word >> points >> type;
  EXPECT_EQ(word, "POINTS");
  EXPECT_GE(points, nodes);
  for (std::size_t i = 0; i < 3 * points; ++i) {
    double x = NAN;
    ASSERT_TRUE(vin >> x) << "point coordinate " << i;
    ASSERT_TRUE(std::isfinite(x));
  }
  std::size_t cells = 0, size = 0;
  vin >> word >> cells >> size;
  EXPECT_EQ(word, "VERTICES");
  EXPECT_EQ(cells, nodes);
  for (std::size_t i = 0; i < size; ++i) vin >> word;
  vin >> word >> cells >> size;
  EXPECT_EQ(word, "LINES");
  EXPECT_EQ(cells, arcs);
  std::size_t read_size = 0;
  for (std::size_t a = 0; a < cells; ++a) {
    std::size_t n = 0;
    ASSERT_TRUE(vin >> n);
    read_size += n + 1;
    std::vector<std::size_t> ids(n);
    for (auto& id : ids) {
      ASSERT_TRUE(vin >> id);
      ASSERT_LT(id, points);
    }
    EXPECT_EQ(ids.front(), j["arcs"][a]["from"].get<std::size_t>());
    EXPECT_EQ(ids.back(), j["arcs"][a]["to"].get<std::size_t>());
  }
  EXPECT_EQ(read_size, size);
  vin >> word >> cells;
  EXPECT_EQ(word, "POINT_DATA");
  EXPECT_EQ(cells, points);
}

TEST(CliReeb, LabelsFollowTheSourcePolygons) {
  // A 4 x 4 grid of quads: 16 polygons, 32 triangles.
  const auto dir = scratch_dir("reeb-quads");
  const fs::path off = dir / "quads.off";
  {
    std::ofstream out(off);
    out << "OFF\n25 16 0\n";
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) out << i << " " << j << " " << 0.1 * ((i * 7 + j * 3) % 5) << "\n";
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        out << "4 " << j * 5 + i << " " << j * 5 + i + 1 << " " << (j + 1) * 5 + i + 1 << " "
            << (j + 1) * 5 + i << "\n";
  }
  const fs::path seg = dir / "q.seg";
  const auto r =
      run_cli("-q reeb " + quote(off.string()) + " --field height --axis z --labels " + quote(seg.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count_lines(read_text(seg)), 16u);
}

TEST(CliReeb, FieldFromAFile) {
  const auto dir = scratch_dir("reeb-file");
  const std::string mesh = source_path("data/torus/torus.obj").string();
  const fs::path values = dir / "h.txt";
  ASSERT_EQ(
      run_cli("field " + quote(mesh) + " --type height --axis x -o " + quote(values.string())).exit_code, 0);
  const json from_file = reeb_json(dir, mesh, "--field " + quote(values.string()));
  const json computed = reeb_json(dir, mesh, "--field height --axis x");
  EXPECT_EQ(from_file["loops"], 1);
  EXPECT_EQ(from_file["nodes"], computed["nodes"]);
  EXPECT_EQ(from_file["field"]["name"], "h.txt");
  EXPECT_EQ(from_file["field"]["parameters"]["file"], values.string());

  const fs::path out = dir / "refused.json", png = dir / "refused.png";
  const auto refused = [&](const fs::path& file) {
    fs::remove(out);
    fs::remove(png);
    const auto r = run_cli("reeb " + quote(mesh) + " --field " + quote(file.string()) + " -o " +
                           quote(out.string()) + " --png " + quote(png.string()));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(file.filename().string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(png));
    return r.err;
  };
  std::vector<double> v = read_values(values);
  ASSERT_EQ(v.size(), 2304u);
  const fs::path shorter = dir / "short.txt";
  write_values(shorter, std::vector<double>(v.begin(), v.end() - 1));
  EXPECT_NE(refused(shorter).find("2303"), std::string::npos);
  const fs::path longer = dir / "long.txt";
  v.push_back(0.5);
  write_values(longer, v);
  EXPECT_NE(refused(longer).find("2305"), std::string::npos);
  v.pop_back();
  const fs::path nan = dir / "nan.txt";
  {
    std::ofstream o(nan);
    for (std::size_t i = 0; i < v.size(); ++i)
      o << (i == 9 ? std::string("nan") : std::to_string(v[i])) << "\n";
  }
  EXPECT_NE(refused(nan).find(":10:"), std::string::npos) << "names the line";
  const fs::path inf = dir / "inf.txt";
  {
    std::ofstream o(inf);
    for (std::size_t i = 0; i < v.size(); ++i)
      o << (i == 0 ? std::string("inf") : std::to_string(v[i])) << "\n";
  }
  refused(inf);
  const fs::path missing = dir / "missing.txt";
  refused(missing);
  // The file indexes the input's vertices: welding would renumber them.
  const auto weld = run_cli("reeb " + quote(mesh) + " --field " + quote(values.string()) +
                            " --weld 1e-6 -o " + quote(out.string()));
  EXPECT_EQ(weld.exit_code, 2);
}

TEST(CliReeb, SimplifyRemovesTheNoise) {
  // A sphere's height plus small deterministic noise: many extrema and saddles, one real branch.
  const auto dir = scratch_dir("reeb-noise");
  const std::string mesh = generated(dir, "sphere --resolution 32", "sphere.off");
  const fs::path height = dir / "h.txt", noisy = dir / "noisy.txt";
  ASSERT_EQ(run_cli("field " + quote(mesh) + " --type height -o " + quote(height.string())).exit_code, 0);
  std::vector<double> v = read_values(height);
  ASSERT_GT(v.size(), 1000u);
  std::uint64_t state = 12345;
  for (double& x : v) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    x += 0.02 * (static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5);
  }
  write_values(noisy, v);
  const json raw = reeb_json(dir, mesh, "--field " + quote(noisy.string()));
  EXPECT_GT(raw["nodes"].size(), 10u);
  EXPECT_EQ(raw["loops"], 0);
  const json simplified = reeb_json(dir, mesh, "--field " + quote(noisy.string()) + " --simplify 0.05");
  EXPECT_EQ(simplified["nodes"].size(), 2u) << "one minimum, one maximum";
  EXPECT_EQ(simplified["arcs"].size(), 1u);
  EXPECT_EQ(simplified["loops"], 0);
  EXPECT_GT(simplified["simplification"]["removed_branches"].get<int>(), 0);
  EXPECT_EQ(simplified["critical_points"], raw["critical_points"]) << "the field's critical points stay";
  const json by_area = reeb_json(dir, mesh, "--field " + quote(noisy.string()) + " --min-area 0.01");
  EXPECT_LT(by_area["nodes"].size(), raw["nodes"].size());
}

TEST(CliReeb, SimplifyLoopsCancelsSmallHandles) {
  const auto dir = scratch_dir("reeb-loops");
  const std::string mesh = source_path("data/torus/torus.obj").string();
  // Height along x on the unit torus (tube radius 1/4): f spans [-1.25, 1.25], the split and the
  // join are at -0.75 and 0.75, so the loop's persistence is 0.6 of the range.
  const json kept = reeb_json(dir, mesh, "--field height --axis x --simplify 0.7");
  EXPECT_EQ(kept["loops"], 1) << "loops stay without --simplify-loops";
  EXPECT_EQ(reeb_json(dir, mesh, "--field height --axis x --simplify 0.5 --simplify-loops")["loops"], 1)
      << "a loop above the threshold stays";
  const json cancelled = reeb_json(dir, mesh, "--field height --axis x --simplify 0.7 --simplify-loops");
  EXPECT_EQ(cancelled["loops"], 0);
  EXPECT_EQ(cancelled["nodes"].size(), 2u);
  EXPECT_EQ(cancelled["simplification"]["removed_loops"], 1);
}

TEST(CliReeb, SeveralComponents) {
  const auto dir = scratch_dir("reeb-components");
  const std::string mesh = generated(dir, "components --resolution 8", "c.off");
  // The cylinder's axis is z: along z it has no loop, across it (x) its two walls make one.
  const json along = reeb_json(dir, mesh, "--field height --axis z");
  EXPECT_EQ(along["components"], 3);
  EXPECT_EQ(along["loops"], 1) << "the torus' loop";
  const json across = reeb_json(dir, mesh, "--field height --axis x");
  EXPECT_EQ(across["components"], 3);
  EXPECT_EQ(across["loops"], 2) << "the torus' loop and the cylinder's";
  std::set<std::size_t> components;
  for (const json& n : across["nodes"]) components.insert(n["component"].get<std::size_t>());
  EXPECT_EQ(components.size(), 3u);
}

TEST(CliReeb, Refusals) {
  const auto dir = scratch_dir("reeb-refusals");
  const fs::path out = dir / "g.json";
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
  expect_refused("reeb " + quote(bad.string()) + " -o " + quote(out.string()), "truncated mesh");
  expect_refused("reeb " + quote((dir / "none.off").string()) + " -o " + quote(out.string()), "missing mesh");
  expect_refused("reeb " + quote(torus), "nothing to do");
  expect_refused("reeb " + quote(torus) + " --field height --axis 1,2 -o " + quote(out.string()), "bad axis");
  expect_refused("reeb " + quote(torus) + " --field geodesic --sources 99999 -o " + quote(out.string()),
                 "bad source");
  expect_refused("reeb " + quote(torus) + " --simplify-loops -o " + quote(out.string()),
                 "loops need --simplify");
  expect_refused("reeb " + quote(torus) + " --simplify 2 -o " + quote(out.string()), "persistence above 1");
  expect_refused("reeb " + quote(torus) + " --png " + quote((dir / "x.png").string()) + " --size 10 -o " +
                     quote(out.string()),
                 "bad size");
  expect_refused("reeb " + quote(torus) + " --png " + quote((dir / "x.png").string()) + " --size 10x10 -o " +
                     quote(out.string()),
                 "tiny size");
  expect_refused("reeb " + quote(torus) + " -o " + quote((dir / "no" / "such" / "g.json").string()),
                 "no output folder");
}

}  // namespace
