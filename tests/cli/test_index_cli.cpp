// End-to-end behaviour of `reebshape index`: add (added / unchanged / updated / failed, exit 2 for a
// bad mesh), query (by id and by file, text and JSON), matrix, list, remove, info; databases that
// are not ours; and crash safety: a writer killed with SIGKILL mid-add leaves a readable library
// holding every shape it committed, while readers (this process, `index query`) work beside it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "index/index_test_util.hpp"
#include "reebshape/index/shape_library.hpp"
#include "reebshape/io/distance_matrix.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "support/run_cli.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using reebshape::testing::count_lines;
using reebshape::testing::quote;
using reebshape::testing::read_text;
using reebshape::testing::run_cli;
using reebshape::testing::scratch_dir;
using namespace reebshape;

std::vector<fs::path> write_meshes(const fs::path& dir, int n) {
  std::vector<fs::path> out;
  for (int k = 0; k < n; ++k) {
    out.push_back(dir / ("m" + std::to_string(k) + ".off"));
    write_mesh(out.back(), test::small_shape(k));
  }
  return out;
}

std::string joined(const std::vector<fs::path>& paths) {
  std::string s;
  for (const fs::path& p : paths) s += " " + quote(p.string());
  return s;
}

void raw_sql(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

TEST(IndexCli, AddQueryMatrixListRemoveInfo) {
  const fs::path dir = scratch_dir("index-cli");
  const fs::path db = dir / "lib.db";
  const std::vector<fs::path> meshes = write_meshes(dir, 5);
  const fs::path classes = dir / "classes.csv";
  reebshape::write_file_atomically(classes, "model_id,class\nm0,capsule\nm1,torus\nm2,necked\nm3,capsule\nm4,torus\n");

  auto r = run_cli("index add " + quote(db.string()) + joined(meshes) + " --classes " + quote(classes.string()) + " -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("5 added, 0 updated, 0 unchanged, 0 failed"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
  r = run_cli("index add " + quote(db.string()) + joined(meshes));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("0 added, 0 updated, 5 unchanged"), std::string::npos) << r.out;
  write_mesh(meshes[4], test::small_shape(8));
  r = run_cli("index add " + quote(db.string()) + joined(meshes));
  EXPECT_NE(r.out.find("0 added, 1 updated, 4 unchanged"), std::string::npos) << r.out;

  r = run_cli("index list " + quote(db.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count_lines(r.out, "m"), 5u) << r.out;
  EXPECT_NE(r.out.find("torus"), std::string::npos);

  // By id: itself excluded, the others ranked, chart pairs given.
  r = run_cli("index query " + quote(db.string()) + " m0 --top 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json q = json::parse(r.out);
  EXPECT_EQ(q["format"], "reebshape.index-query/1");
  EXPECT_TRUE(q["query"]["in_library"].get<bool>());
  EXPECT_EQ(q["candidates"], 4);
  ASSERT_EQ(q["results"].size(), 3u);
  for (const json& hit : q["results"]) {
    EXPECT_NE(hit["id"], "m0");
    EXPECT_FALSE(hit["pairs"].empty());
    EXPECT_TRUE(fs::exists(hit["path"].get<std::string>()));
  }
  EXPECT_LE(q["results"][0]["distance"].get<double>(), q["results"][1]["distance"].get<double>());
  // By file: the same shape comes first at distance 0.
  r = run_cli("index query " + quote(db.string()) + " " + quote(meshes[2].string()) + " --method hungarian");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, columns, first;
  std::getline(lines, header);
  std::getline(lines, columns);
  std::getline(lines, first);
  EXPECT_NE(header.find("hungarian against 5 shapes"), std::string::npos) << r.out;
  EXPECT_NE(first.find(" m2 "), std::string::npos) << r.out;
  EXPECT_NE(first.find("0.000000"), std::string::npos) << r.out;
  r = run_cli("index query " + quote(db.string()) + " m1 --method d2 --partial --prefilter 2 --top 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(2 matched)"), std::string::npos) << r.out;

  // The matrix reads back with io's reader: ids of the library, zero diagonal.
  const fs::path csv = dir / "distances.csv";
  r = run_cli("index matrix " + quote(db.string()) + " -o " + quote(csv.string()) + " --method hba");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(read_text(csv).starts_with("id,m0,m1,m2,m3,m4\nm0,")) << read_text(csv);
  const DistanceMatrix m = read_distance_matrix(csv);
  ASSERT_EQ(m.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(m.at(i, i), 0.0, 1e-12);

  r = run_cli("index remove " + quote(db.string()) + " m1 nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "reebshape: " + db.string() + ": no shape nope\n");
  r = run_cli("index remove " + quote(db.string()) + " m1 m3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("index info --json " + quote(db.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json info = json::parse(r.out);
  EXPECT_EQ(info["shapes"], 3);
  EXPECT_EQ(info["classes"], (json{{"capsule", 1}, {"necked", 1}, {"torus", 1}}));
  EXPECT_EQ(info["integrity"], "ok");
  EXPECT_EQ(info["schema_version"], 1);
  EXPECT_EQ(info["signature_params"]["field"]["name"], "features");
  EXPECT_GT(info["bytes_per_shape"].get<double>(), 0.0);
}

TEST(IndexCli, QueryPictureHasTheQueryAndItsFirstResults) {
  const fs::path dir = scratch_dir("index-cli-png");
  const fs::path db = dir / "lib.db";
  const std::vector<fs::path> meshes = write_meshes(dir, 4);
  ASSERT_EQ(run_cli("index add " + quote(db.string()) + joined(meshes)).exit_code, 0);
  const fs::path png = dir / "query.png";
  auto r = run_cli("index query " + quote(db.string()) + " m0 --top 3 --png-results 2 --size 120x100 --png " +
                   quote(png.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string p = read_text(png);
  ASSERT_GT(p.size(), 24u);
  EXPECT_EQ(p.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // IHDR: width and height, big-endian, at bytes 16 and 20. Three tiles (the query and two
  // results) of 120 pixels; 100 pixels plus the caption strip.
  const auto be32 = [&](std::size_t at) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(p[at])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(p[at + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(p[at + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(p[at + 3]));
  };
  EXPECT_EQ(be32(16), 360u);
  EXPECT_GT(be32(20), 100u);
  // A shape whose mesh is gone cannot be drawn: one line, exit 2, no picture.
  fs::remove(meshes[1]);
  fs::remove(png);
  r = run_cli("index query " + quote(db.string()) + " m1 --png " + quote(png.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_FALSE(fs::exists(png));
}

TEST(IndexCli, BadMeshIsOneLineAndTheRestIsIndexed) {
  const fs::path dir = scratch_dir("index-cli-bad");
  const fs::path db = dir / "lib.db";
  std::vector<fs::path> meshes = write_meshes(dir, 2);
  const fs::path bad = dir / "bad.off";
  reebshape::write_file_atomically(bad, "OFF\n3 1 0\n0 0 0\n");
  meshes.insert(meshes.begin() + 1, bad);
  const auto r = run_cli("index add " + quote(db.string()) + joined(meshes) + " --class x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  EXPECT_TRUE(r.err.starts_with("reebshape: " + bad.string() + ":")) << r.err;
  EXPECT_NE(r.out.find("2 added, 0 updated, 0 unchanged, 1 failed"), std::string::npos) << r.out;
  EXPECT_EQ(open_library(db, OpenMode::read_only).size(), 2u);
}

TEST(IndexCli, DatabasesThatAreNotOursExit2WithOneLine) {
  const fs::path dir = scratch_dir("index-cli-notours");
  const fs::path text = dir / "text.db";
  reebshape::write_file_atomically(text, "not a database\n");
  const fs::path other = dir / "other.db";
  raw_sql(other, "CREATE TABLE t(x); INSERT INTO t VALUES(1);");
  const fs::path newer = dir / "newer.db";
  { open_library(newer, OpenMode::create); }
  raw_sql(newer, "PRAGMA user_version = 7;");
  const fs::path corrupt = dir / "corrupt.db";
  {
    ShapeLibrary lib = open_library(corrupt, OpenMode::create);
    std::vector<ShapeWrite> writes;
    for (int i = 0; i < 30; ++i) {
      ShapeWrite w;
      w.signature = test::synthetic_signature(static_cast<std::uint64_t>(i));
      w.record = {"s" + std::to_string(i), "", "/x.off", "fnv1a64:0", 1, 5, 0.1, ""};
      writes.push_back(std::move(w));
    }
    lib.add_or_update(writes);
  }
  {
    std::fstream f(corrupt, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);  // page 2
    for (int i = 0; i < 4096; ++i) f.put(static_cast<char>(i * 131 + 7));
  }
  const std::pair<fs::path, std::string> cases[] = {
      {text, "not a reebshape shape library (not an SQLite database)"},
      {other, "another application"},
      {newer, "schema version 7 is newer than this build reads (1)"},
      {corrupt, "corrupt database"},
      {dir / "absent.db", "no such shape library"}};
  for (const auto& [db, what] : cases) {
    for (const std::string cmd : {"index list ", "index info ", "index query ", "index add "}) {
      const std::string extra = cmd == "index query " ? " m0" : cmd == "index add " ? " " + quote((dir / "none.off").string()) : "";
      if (cmd == "index add " && db.filename() == "absent.db") continue;  // add creates it
      const auto r = run_cli(cmd + quote(db.string()) + extra);
      SCOPED_TRACE(cmd + db.string());
      EXPECT_EQ(r.exit_code, 2);
      EXPECT_EQ(count_lines(r.err), 1u) << r.err;
      EXPECT_TRUE(r.err.starts_with("reebshape: " + db.string() + ": ")) << r.err;
      EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    }
  }
  EXPECT_EQ(read_text(text), "not a database\n");  // untouched
}

/// `reebshape args...` started in the background (stdout and stderr to files), not waited for.
pid_t spawn_cli(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv_s = {REEBSHAPE_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, REEBSHAPE_CLI, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0);
  return pid;
}

TEST(IndexCli, KilledMidAddLosesNothingCommittedAndReadersWorkBeside) {
  const fs::path dir = scratch_dir("index-cli-kill");
  const int n = 24;
  const std::vector<fs::path> meshes = write_meshes(dir, n);
  for (const int batch : {1, 3}) {
    SCOPED_TRACE("batch " + std::to_string(batch));
    const fs::path db = dir / ("lib" + std::to_string(batch) + ".db");
    { open_library(db, OpenMode::create); }  // so that readers can open it from the start
    std::vector<std::string> args = {"index", "add", db.string(), "-j", "1", "--batch", std::to_string(batch)};
    for (const fs::path& m : meshes) args.push_back(m.string());
    const pid_t child = spawn_cli(args, dir / "add.log");
    ASSERT_GT(child, 0);

    // Readers while the writer adds: this process, and `index query` once there is something.
    std::size_t seen = 0, reads = 0, queries = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (seen < 6 + static_cast<std::size_t>(batch) && std::chrono::steady_clock::now() < deadline) {
      const ShapeLibrary reader = open_library(db, OpenMode::read_only);
      const std::vector<ShapeEntry> entries = reader.load_signatures();
      EXPECT_GE(entries.size(), seen);  // commits only ever add
      seen = entries.size();
      ++reads;
      if (seen >= 2 && queries == 0) {
        const auto q = run_cli("index query " + quote(db.string()) + " m0 --top 1");
        EXPECT_EQ(q.exit_code, 0) << q.err;
        ++queries;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    const bool killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    EXPECT_TRUE(killed) << "the writer finished before it was killed; add more or larger meshes";
    EXPECT_GT(reads, 1u);
    EXPECT_EQ(queries, 1u);

    // It opens (quick_check), the full integrity check is ok, every committed shape decodes, and
    // the shapes present are complete: a record always has its signature.
    std::size_t committed = 0;
    {
      // Read-only first: a reader alone after the crash (the WAL left behind is read, not replayed).
      const ShapeLibrary reader = open_library(db, OpenMode::read_only);
      EXPECT_EQ(reader.load_signatures().size(), reader.size());
      ShapeLibrary lib = open_library(db, OpenMode::read_write);
      const LibraryInfo info = lib.info(true);
      EXPECT_EQ(info.integrity, "ok");
      const std::vector<ShapeEntry> entries = lib.load_signatures();
      committed = entries.size();
      EXPECT_EQ(lib.list().size(), committed);
      EXPECT_GE(committed, seen);
      if (killed) {
        EXPECT_LT(committed, static_cast<std::size_t>(n));
      }
      for (const ShapeEntry& e : entries) EXPECT_FALSE(e.signature.charts.empty()) << e.id;
    }
    std::printf("batch %d: killed after %zu of %d shapes committed (%zu reads beside the writer)\n", batch,
                committed, n, reads);
    // Running it again completes the job: the committed ones are unchanged.
    const auto again = run_cli("index add " + quote(db.string()) + joined(meshes));
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(again.out.find(std::to_string(n - committed) + " added, 0 updated, " + std::to_string(committed) +
                             " unchanged"),
              std::string::npos)
        << again.out;
    EXPECT_EQ(open_library(db, OpenMode::read_only).size(), static_cast<std::size_t>(n));
  }
}

}  // namespace
