// End-to-end behaviour of `reebshape eval-retrieval` on a small generated distances.csv and
// classes.csv: the JSON's numbers against the library, query subsets (list and file), the picture,
// and refusals (one line on stderr, exit 2, no output file).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reebshape/eval/retrieval_metrics.hpp"
#include "reebshape/io/distance_matrix.hpp"
#include "reebshape/io/write_mesh.hpp"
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
  fs::path root, distances, classes;
  DistanceMatrix matrix;
  std::vector<ModelClass> cls;
};

/// Classes A (5 models), B (4), C (1, a singleton): close inside a class, with noise and ties.
Files make_files(const std::string& name) {
  Files f;
  f.root = scratch_dir(name);
  f.distances = f.root / "distances.csv";
  f.classes = f.root / "classes.csv";
  const std::vector<std::string> cls = {"A", "B", "A", "A", "B", "C", "B", "A", "B", "A"};
  std::string classes_csv = "model_id,class\n";
  for (std::size_t i = 0; i < cls.size(); ++i) {
    f.matrix.ids.push_back(std::to_string(i + 1));
    f.cls.push_back({f.matrix.ids.back(), cls[i]});
    classes_csv += f.matrix.ids.back() + "," + cls[i] + "\n";
  }
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> noise(0, 3);  // few values: ties
  const std::size_t n = cls.size();
  f.matrix.values.resize(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      f.matrix.values[i * n + j] = i == j ? 0.0 : (cls[i] == cls[j] ? 1.0 : 3.0) + 0.25 * noise(rng);
  write_distance_matrix(f.distances, f.matrix);
  write_file_atomically(f.classes, classes_csv);
  return f;
}

std::string args(const Files& f) {
  return "eval-retrieval --distances " + quote(f.distances.string()) + " --classes " +
         quote(f.classes.string());
}

void expect_scores(const json& j, const RetrievalScores& s, double e_cap, const std::string& what) {
  EXPECT_NEAR(j["nn"].get<double>(), s.nn, 1e-12) << what;
  EXPECT_NEAR(j["ft"].get<double>(), s.ft, 1e-12) << what;
  EXPECT_NEAR(j["st"].get<double>(), s.st, 1e-12) << what;
  EXPECT_NEAR(j["e"].get<double>(), s.e, 1e-12) << what;
  EXPECT_NEAR(j["dcg"].get<double>(), s.dcg, 1e-12) << what;
  EXPECT_NEAR(j["e_cap"].get<double>(), e_cap, 1e-12) << what;
}

TEST(CliEvalRetrieval, ScoresMatchTheLibrary) {
  const Files f = make_files("eval-retrieval");
  const fs::path out = f.root / "eval.json";
  const auto r = run_cli("-q " + args(f) + " -o " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("mean of 2 classes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mean of queries"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("skipped: 1 query(ies)"), std::string::npos) << r.out;
  const json j = json::parse(read_text(out));
  EXPECT_EQ(j["format"], "reebshape.eval-retrieval/1");
  EXPECT_EQ(j["models"], 10);
  EXPECT_EQ(j["queries"], 9);
  EXPECT_EQ(j["skipped_queries"], json::array({"6"}));
  EXPECT_EQ(j["e_cutoff"], 9);  // N - 1 < 32

  const RetrievalEvaluation ev = evaluate_retrieval(f.matrix, f.cls);
  expect_scores(j["overall"], ev.overall, ev.e_cap, "overall");
  expect_scores(j["macro"], ev.macro, ev.e_cap_macro, "macro");
  ASSERT_EQ(j["classes"].size(), 3u);
  EXPECT_EQ(j["classes"][0]["class"], "A");
  EXPECT_EQ(j["classes"][0]["models"], 5);
  expect_scores(j["classes"][1], ev.per_class[1].scores, ev.per_class[1].e_cap, "class B");
  EXPECT_EQ(j["classes"][2]["queries"], 0);
  EXPECT_TRUE(j["classes"][2]["nn"].is_null());
  ASSERT_EQ(j["per_query"].size(), 9u);
  for (std::size_t q = 0; q < 9; ++q) {
    EXPECT_EQ(j["per_query"][q]["id"], f.matrix.ids[ev.per_query[q].model]);
    expect_scores(j["per_query"][q], ev.per_query[q].scores, ev.per_query[q].e_cap,
                  "query " + std::to_string(q));
  }
  // Every class is close inside: a perfect ranking, so the top scores and E at its cap.
  EXPECT_EQ(j["overall"]["nn"].get<double>(), 1.0);
  EXPECT_EQ(j["overall"]["dcg"].get<double>(), 1.0);
  EXPECT_NEAR(j["overall"]["e"].get<double>(), j["overall"]["e_cap"].get<double>(), 1e-12);
  ASSERT_EQ(j["pr_curve"]["recall"].size(), 20u);
  EXPECT_EQ(j["pr_curve"]["recall"][19], 1.0);
  EXPECT_EQ(j["pr_curve"]["precision"][19], 1.0);
}

TEST(CliEvalRetrieval, QuerySubsetsAndPicture) {
  const Files f = make_files("eval-retrieval-queries");
  const fs::path out = f.root / "eval.json", ids = f.root / "ids.txt";
  auto r = run_cli("-q " + args(f) + " --queries 3,2,6 -o " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = json::parse(read_text(out));
  EXPECT_EQ(j["queries"], 2);
  EXPECT_EQ(j["per_query"][0]["id"], "2");
  EXPECT_EQ(j["per_query"][1]["id"], "3");
  EXPECT_EQ(j["skipped_queries"], json::array({"6"}));
  EXPECT_EQ(j["classes"][0]["models"], 5);  // class sizes count every model, not the queries

  write_file_atomically(ids, "# queries\n1\n10\n");
  r = run_cli("-q " + args(f) + " --queries " + quote(ids.string()) + " -o " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = json::parse(read_text(out));
  EXPECT_EQ(j["queries"], 2);
  EXPECT_EQ(j["per_query"][1]["id"], "10");

  const fs::path png = f.root / "pr.png";
  r = run_cli("-q " + args(f) + " --png " + quote(png.string()));
  if (r.exit_code == 2 && r.err.find("--png") != std::string::npos) return;  // built without rendering
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(png).substr(1, 3), "PNG");
}

TEST(CliEvalRetrieval, BadInputIsOneLineAndExitTwo) {
  const Files f = make_files("eval-retrieval-bad");
  const fs::path out = f.root / "eval.json", png = f.root / "pr.png";
  const auto refused = [&](const std::string& extra, const std::string& part) {
    const auto r = run_cli(args(f) + extra + " -o " + quote(out.string()));
    EXPECT_EQ(r.exit_code, 2) << extra;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << extra;
  };
  // A malformed distances.csv: a non-numeric cell on line 3.
  std::string text = read_text(f.distances);
  const std::size_t line3 = text.find('\n', text.find('\n') + 1) + 1;
  text.replace(text.find(',', line3) + 1, 1, "x");
  write_file_atomically(f.distances, text);
  refused("", "distances.csv:3: column 2 (id '1'): not a number");
  // A missing row, a missing class, an unknown query.
  write_file_atomically(f.distances, "id,1,2\n1,0,1\n");
  refused("", "distances.csv: no row for id '2'");
  write_distance_matrix(f.distances, f.matrix);
  write_file_atomically(f.classes, "model_id,class\n1,A\n");
  refused("", "no class for model 2");
  write_file_atomically(f.classes, "model_id,class\n1,A\n2\n");
  refused("", "classes.csv:3: expected \"model_id,class\"");
  const Files g = make_files("eval-retrieval-bad2");
  const auto r =
      run_cli(args(g) + " --queries 4,nope -o " + quote(out.string()) + " --png " + quote(png.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(png));
  // Only singletons: nothing to score.
  write_file_atomically(g.classes, "model_id,class\n1,a\n2,b\n3,c\n4,d\n5,e\n6,f\n7,g\n8,h\n9,i\n10,j\n");
  const auto none = run_cli(args(g));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no query to score"), std::string::npos) << none.err;
}

}  // namespace
