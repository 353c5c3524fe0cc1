// Crash safety at the library level: a child process (this test executable, re-run on a test that
// only runs when asked) writes batches of 40 shapes in one transaction each, as fast as it can, so
// that most SIGKILLs land inside a transaction; the parent kills it at random moments. After each
// kill the library opens, passes integrity_check, holds a whole number of batches (a transaction
// is all or nothing) and every signature decodes to what was written. The end-to-end version
// (the real `index add` killed) is in tests/cli/test_index_cli.cpp.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <thread>

#include "index_test_util.hpp"
#include "reebshape/index/shape_library.hpp"
#include "reebshape/index/signature_blob.hpp"

extern char** environ;

namespace reebshape::test {
namespace {

constexpr int kBatch = 40;

ShapeWrite numbered(int i) {
  ShapeWrite w;
  w.signature = synthetic_signature(static_cast<std::uint64_t>(i), 8, 32);
  w.record = {"s" + std::to_string(100000 + i), "c", "/x.off", "fnv1a64:" + std::to_string(i), 1, 8, 0.0, ""};
  return w;
}

// The child: runs only with REEBSHAPE_CRASH_DB set; appends batches until killed.
TEST(CrashChild, WriteBatchesUntilKilled) {
  const char* path = std::getenv("REEBSHAPE_CRASH_DB");
  if (!path) GTEST_SKIP() << "the child of CrashSafety.KilledWriter";
  ShapeLibrary lib = open_library(path, OpenMode::read_write);
  for (int next = static_cast<int>(lib.size());; next += kBatch) {
    std::vector<ShapeWrite> batch;
    for (int i = next; i < next + kBatch; ++i) batch.push_back(numbered(i));
    lib.add_or_update(batch);
  }
}

TEST(CrashSafety, KilledWriterLeavesWholeBatches) {
  TempDir dir;
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_ms(0, 150);
  for (int round = 0; round < 6; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const fs::path db = dir / ("lib" + std::to_string(round) + ".db");
    { open_library(db, OpenMode::create); }
    std::string self = fs::read_symlink("/proc/self/exe").string();
    std::string filter = "--gtest_filter=CrashChild.*";
    char* argv[] = {self.data(), filter.data(), nullptr};
    std::vector<std::string> env_s = {"REEBSHAPE_CRASH_DB=" + db.string()};
    for (char** e = environ; *e; ++e) env_s.emplace_back(*e);
    std::vector<char*> env;
    for (std::string& e : env_s) env.push_back(e.data());
    env.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    pid_t child = -1;
    ASSERT_EQ(posix_spawn(&child, self.c_str(), &actions, nullptr, argv, env.data()), 0);
    posix_spawn_file_actions_destroy(&actions);

    // A reader beside the writer until the first batch is committed (the child's start-up takes
    // seconds under the sanitizers, so a fixed delay would kill it before it wrote anything), then
    // a random delay more, so that the kill lands at a random point of the writes.
    std::size_t reads = 0;
    OpenParams fast;
    fast.quick_check = false;
    const auto read_beside = [&] {
      const ShapeLibrary reader = open_library(db, OpenMode::read_only, fast);
      EXPECT_EQ(reader.size() % kBatch, 0u);
      ++reads;
      return reader.size();
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (read_beside() == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(delay_ms(rng));
    while (std::chrono::steady_clock::now() < until) read_beside();
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status)) << "the child stopped by itself";

    const ShapeLibrary lib = open_library(db, OpenMode::read_write);
    EXPECT_EQ(lib.info(true).integrity, "ok");
    const std::vector<ShapeEntry> entries = lib.load_signatures();
    EXPECT_EQ(entries.size() % kBatch, 0u) << entries.size();
    for (std::size_t i = 0; i < entries.size(); ++i) {
      ASSERT_EQ(entries[i].id, "s" + std::to_string(100000 + i));
      ASSERT_EQ(encode_signature(entries[i].signature), encode_signature(*numbered(static_cast<int>(i)).signature));
    }
    std::printf("round %d: %zu shapes after the kill (%zu reads beside the writer)\n", round, entries.size(), reads);
    EXPECT_GT(entries.size(), 0u) << "the first batch was seen committed before the kill";
  }
}

}  // namespace
}  // namespace reebshape::test
