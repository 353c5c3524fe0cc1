// The shape library on its own (synthetic signatures): schema and pragmas, writes, removal with
// its cascade, listing, info, and every kind of file that is not a library we can read.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <fstream>
#include <functional>

#include "index_test_util.hpp"
#include "reebshape/index/shape_library.hpp"
#include "reebshape/index/signature_blob.hpp"

namespace reebshape::test {
namespace {

ShapeWrite shape_write(const std::string& id, std::uint64_t seed, const std::string& cls = "") {
  ShapeWrite w;
  w.signature = synthetic_signature(seed);
  w.record.id = id;
  w.record.cls = cls;
  w.record.path = "/data/" + id + ".off";
  w.record.content_hash = "fnv1a64:" + std::to_string(seed);
  w.record.faces = w.signature->faces;
  w.record.charts = static_cast<std::uint32_t>(w.signature->charts.size());
  w.record.seconds = 0.25;
  return w;
}

/// Runs SQL on a file with a plain sqlite3 connection (another application, or a saboteur).
void raw_sql(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  EXPECT_EQ(rc, SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

std::int64_t raw_integer(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::int64_t v = -1;
  if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return v;
}

TEST(ShapeLibrary, CreatesTheVersionedSchema) {
  TempDir dir;
  const fs::path db = dir / "lib.db";
  {
    ShapeLibrary lib = open_library(db, OpenMode::create);
    EXPECT_EQ(lib.size(), 0u);
    EXPECT_EQ(lib.signature_params(), signature_params_json(SignatureParams{}));
    EXPECT_NE(lib.signature_params().find("\"features\""), std::string::npos) << lib.signature_params();
  }
  EXPECT_EQ(raw_integer(db, "PRAGMA application_id"), kLibraryApplicationId);
  EXPECT_EQ(raw_integer(db, "PRAGMA user_version"), kLibrarySchemaVersion);
  EXPECT_EQ(raw_integer(db, "SELECT count(*) FROM meta WHERE key = 'format' AND value = 'reebshape.shape-library'"), 1);
  EXPECT_EQ(raw_integer(db, "SELECT count(*) FROM meta WHERE key = 'schema_version' AND value = '1'"), 1);
  // WAL is the file's journal mode (persistent), so every later connection uses it.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(raw, "PRAGMA journal_mode", -1, &s, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)), "wal");
  sqlite3_finalize(s);
  sqlite3_close(raw);
}

TEST(ShapeLibrary, AddListFindLoadRemove) {
  TempDir dir;
  const fs::path db = dir / "lib.db";
  ShapeLibrary lib = open_library(db, OpenMode::create);
  const std::vector<ShapeWrite> writes = {shape_write("b", 2, "cat"), shape_write("a", 1, "dog"),
                                          shape_write("c", 3)};
  lib.add_or_update(writes);
  ASSERT_EQ(lib.size(), 3u);
  const std::vector<ShapeRecord> records = lib.list();
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0].id, "a");  // by id
  EXPECT_EQ(records[0].cls, "dog");
  EXPECT_EQ(records[2].cls, "");  // NULL class
  EXPECT_EQ(records[1].content_hash, "fnv1a64:2");
  EXPECT_EQ(records[1].faces, 1002u);
  EXPECT_EQ(records[1].charts, 5u);
  EXPECT_DOUBLE_EQ(records[1].seconds, 0.25);
  EXPECT_EQ(records[1].added.size(), 24u) << records[1].added;  // 2024-01-02T03:04:05.678Z
  EXPECT_EQ(records[1].added.back(), 'Z');
  EXPECT_FALSE(lib.find("zz").has_value());
  ASSERT_TRUE(lib.find("c").has_value());

  const std::vector<ShapeEntry> all = lib.load_signatures();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[1].id, "b");
  EXPECT_EQ(all[1].cls, "cat");
  EXPECT_EQ(encode_signature(all[1].signature), encode_signature(*writes[0].signature));
  const std::vector<std::string> some = {"c", "nope", "a"};
  const std::vector<ShapeEntry> picked = lib.load_signatures(some);
  ASSERT_EQ(picked.size(), 2u);
  EXPECT_EQ(picked[0].id, "c");
  EXPECT_EQ(picked[1].id, "a");
  const std::vector<ShapeEntry> d2 = lib.load_d2();
  ASSERT_EQ(d2.size(), 3u);
  EXPECT_EQ(d2[0].signature.d2, writes[1].signature->d2);
  EXPECT_TRUE(d2[0].signature.charts.empty());

  // Update: the signature and record replaced; a record-only write changes class and path.
  ShapeWrite changed = shape_write("a", 11, "wolf");
  lib.add_or_update(std::span(&changed, 1));
  EXPECT_EQ(lib.find("a")->cls, "wolf");
  EXPECT_EQ(encode_signature(lib.load_signatures(std::vector<std::string>{"a"})[0].signature),
            encode_signature(*changed.signature));
  ShapeWrite record_only{lib.find("a").value(), std::nullopt};
  record_only.record.cls = "fox";
  record_only.record.path = "/elsewhere/a.off";
  lib.add_or_update(std::span(&record_only, 1));
  EXPECT_EQ(lib.find("a")->cls, "fox");
  EXPECT_EQ(lib.find("a")->path, "/elsewhere/a.off");
  EXPECT_EQ(lib.find("a")->content_hash, "fnv1a64:11");
  ShapeWrite missing{shape_write("zz", 1).record, std::nullopt};
  EXPECT_THROW(lib.add_or_update(std::span(&missing, 1)), Error);
  EXPECT_EQ(lib.size(), 3u);  // the failed batch wrote nothing

  // Removal cascades to the signatures.
  const std::vector<std::string> gone = {"b", "unknown"};
  EXPECT_EQ(lib.remove(gone), std::vector<std::string>{"b"});
  EXPECT_EQ(lib.size(), 2u);
  EXPECT_EQ(raw_integer(db, "SELECT count(*) FROM signatures"), 2);
  EXPECT_EQ(lib.load_signatures().size(), 2u);
}

TEST(ShapeLibrary, InfoCountsClassesAndSizes) {
  TempDir dir;
  ShapeLibrary lib = open_library(dir / "lib.db", OpenMode::create);
  std::vector<ShapeWrite> writes;
  for (int i = 0; i < 20; ++i) writes.push_back(shape_write("s" + std::to_string(i), i, i % 3 == 0 ? "" : i % 3 == 1 ? "x" : "y"));
  lib.add_or_update(writes);
  const LibraryInfo info = lib.info();
  EXPECT_EQ(info.shapes, 20u);
  EXPECT_EQ(info.schema_version, 1);
  ASSERT_EQ(info.classes.size(), 3u);
  EXPECT_EQ(info.classes[0], (std::pair<std::string, std::size_t>{"", 7}));
  EXPECT_EQ(info.classes[1], (std::pair<std::string, std::size_t>{"x", 7}));
  EXPECT_EQ(info.classes[2], (std::pair<std::string, std::size_t>{"y", 6}));
  EXPECT_EQ(info.integrity, "ok");
  const std::size_t blob = encode_signature(*writes[0].signature).size() + encode_d2(writes[0].signature->d2).size();
  EXPECT_EQ(info.signature_bytes, 20 * blob);
  EXPECT_GT(info.bytes_per_shape, static_cast<double>(blob));
  EXPECT_LT(info.bytes_per_shape, 4.0 * static_cast<double>(blob));
  EXPECT_GT(info.file_bytes + info.wal_bytes, 0u);
  EXPECT_EQ(info.signature_params, lib.signature_params());
}

TEST(ShapeLibrary, ReadOnlyAndModes) {
  TempDir dir;
  const fs::path db = dir / "lib.db";
  expect_input_error([&] { open_library(db, OpenMode::read_only); }, {db.string() + ": no such shape library"});
  expect_input_error([&] { open_library(db, OpenMode::read_write); }, {"no such shape library"});
  EXPECT_FALSE(fs::exists(db));
  {
    ShapeLibrary lib = open_library(db, OpenMode::create);
    const ShapeWrite w = shape_write("a", 1);
    lib.add_or_update(std::span(&w, 1));
  }
  const ShapeLibrary ro = open_library(db, OpenMode::read_only);
  EXPECT_TRUE(ro.read_only());
  EXPECT_EQ(ro.size(), 1u);
  ShapeLibrary rw = open_library(db, OpenMode::read_write);  // beside the reader
  const ShapeWrite w = shape_write("b", 2);
  rw.add_or_update(std::span(&w, 1));
  EXPECT_EQ(ro.size(), 2u);  // the reader sees the commit
  ShapeLibrary moved = std::move(rw);
  EXPECT_EQ(moved.size(), 2u);
  ShapeLibrary ro2 = open_library(db, OpenMode::read_only);
  EXPECT_THROW(ro2.add_or_update(std::span(&w, 1)), Error);
  EXPECT_THROW(ro2.remove(std::vector<std::string>{"a"}), Error);
}

TEST(ShapeLibrary, RefusesWhatIsNotOurs) {
  TempDir dir;
  // A text file named .db.
  const fs::path text = dir / "notes.db";
  std::ofstream(text) << "id,class\nfoo,bar\n";
  for (const OpenMode mode : {OpenMode::create, OpenMode::read_only})
    expect_input_error([&] { open_library(text, mode); }, {text.string() + ": not a reebshape shape library (not an SQLite database)"});
  // A short binary file.
  const fs::path tiny = dir / "tiny.db";
  std::ofstream(tiny) << "SQLite";
  expect_input_error([&] { open_library(tiny, OpenMode::read_only); }, {"not an SQLite database"});
  // A folder.
  expect_input_error([&] { open_library(dir.path(), OpenMode::create); }, {"a folder"});

  // Another application's SQLite database: refused, and left as it was.
  const fs::path other = dir / "other.db";
  raw_sql(other, "CREATE TABLE photos(id INTEGER PRIMARY KEY, name TEXT); INSERT INTO photos(name) VALUES('x');");
  for (const OpenMode mode : {OpenMode::create, OpenMode::read_write, OpenMode::read_only})
    expect_input_error([&] { open_library(other, mode); }, {other.string() + ":", "another application"});
  EXPECT_EQ(raw_integer(other, "SELECT count(*) FROM sqlite_master"), 1);
  EXPECT_EQ(raw_integer(other, "PRAGMA application_id"), 0);
  const fs::path foreign = dir / "foreign.db";
  raw_sql(foreign, "PRAGMA application_id = 1234; CREATE TABLE t(x);");
  expect_input_error([&] { open_library(foreign, OpenMode::read_only); }, {"application_id 0x000004d2"});

  // An empty SQLite database is a library only when creating one.
  const fs::path empty = dir / "empty.db";
  raw_sql(empty, "PRAGMA user_version = 0;");
  expect_input_error([&] { open_library(empty, OpenMode::read_only); }, {"an empty database"});

  // A newer schema.
  const fs::path newer = dir / "newer.db";
  { open_library(newer, OpenMode::create); }
  raw_sql(newer, "PRAGMA user_version = 2;");
  for (const OpenMode mode : {OpenMode::create, OpenMode::read_only})
    expect_input_error([&] { open_library(newer, mode); }, {newer.string() + ":", "schema version 2 is newer than this build reads (1)"});

  // Our id but not our tables.
  const fs::path hollow = dir / "hollow.db";
  raw_sql(hollow, "PRAGMA application_id = 1381190722; PRAGMA user_version = 1; CREATE TABLE meta(k);");
  expect_input_error([&] { open_library(hollow, OpenMode::read_only); }, {"without its tables"});
}

/// A library of `n` shapes (every other one with a signature of 40 charts: a row of 7 kB, over
/// two overflow pages), checkpointed into the main file (no WAL left); returns its page size.
std::uint64_t make_library(const fs::path& db, int n) {
  {
    ShapeLibrary lib = open_library(db, OpenMode::create);
    std::vector<ShapeWrite> writes;
    for (int i = 0; i < n; ++i) {
      writes.push_back(shape_write("s" + std::to_string(i), i));
      if (i % 2) writes.back().signature = synthetic_signature(i, 40, 32);
    }
    lib.add_or_update(writes);
  }
  EXPECT_FALSE(fs::exists(db.string() + "-wal"));  // the last connection checkpointed
  return static_cast<std::uint64_t>(raw_integer(db, "PRAGMA page_size"));
}

void overwrite(const fs::path& path, std::uint64_t offset, std::uint64_t bytes, std::uint64_t seed) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(offset));
  std::mt19937_64 rng(seed);
  for (std::uint64_t i = 0; i < bytes; ++i) f.put(static_cast<char>(rng()));
}

TEST(ShapeLibrary, CorruptPagesAreInputErrors) {
  TempDir dir;
  // Every page after the first, in turn, overwritten by garbage. A writer's open refuses it
  // (quick_check); a reader, which does not run it, is refused by SQLite's page checks or a blob's
  // checksum as soon as it reads the page. One line naming the file; never a crash or a wrong value.
  const fs::path pristine = dir / "pristine.db";
  const std::uint64_t page = make_library(pristine, 30);
  const std::uint64_t pages = fs::file_size(pristine) / page;
  ASSERT_GE(pages, 30u);
  const auto expect_refused = [](const fs::path& db, const std::function<void()>& f, const char* what) {
    try {
      f();
      ADD_FAILURE() << what << ": garbage went unnoticed";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_TRUE(m.starts_with(db.string() + ": ")) << m;
    }
  };
  std::size_t by_checksum = 0;
  for (std::uint64_t p = 1; p < pages; ++p) {
    SCOPED_TRACE("page " + std::to_string(p + 1));
    const fs::path db = dir / ("bad" + std::to_string(p) + ".db");
    fs::copy_file(pristine, db);
    overwrite(db, p * page, page, p);
    expect_refused(db, [&] { open_library(db, OpenMode::read_write); }, "read_write open");
    expect_refused(db, [&] {
      const ShapeLibrary lib = open_library(db, OpenMode::read_only);
      lib.list();
      lib.load_d2();
      try {
        lib.load_signatures();
      } catch (const InputError& e) {
        by_checksum += std::string(e.what()).find("checksum") != std::string::npos;
        throw;
      }
    }, "reader");
    fs::remove(db);
  }
  EXPECT_GT(by_checksum, 0u);  // an overflow page of a blob: only the checksum can tell
  // The header page: no longer SQLite at all.
  const fs::path head = dir / "head.db";
  fs::copy_file(pristine, head);
  overwrite(head, 0, page, 99);
  expect_input_error([&] { open_library(head, OpenMode::read_only); }, {"not an SQLite database"});
}

TEST(ShapeLibrary, OtherSignatureParametersAreRefused) {
  TempDir dir;
  SignatureParams other;
  other.d2_bins = 32;
  OpenParams params;
  params.signature = other;
  const ShapeLibrary lib = open_library(dir / "lib.db", OpenMode::create, params);
  EXPECT_NO_THROW(require_same_params(lib, other));
  expect_input_error([&] { require_same_params(lib, SignatureParams{}); }, {"computed with other parameters"});
}

TEST(ContentHash, Fnv1a64) {
  // Reference values of 64-bit FNV-1a.
  EXPECT_EQ(content_hash(std::string_view("")), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(content_hash(std::string_view("a")), "fnv1a64:af63dc4c8601ec8c");
  EXPECT_EQ(content_hash(std::string_view("foobar")), "fnv1a64:85944171f73967e8");
}

TEST(ShapeLibrary, QuickCheckCost) {
  // Opening an existing library for writing runs PRAGMA quick_check: it must stay cheap.
  TempDir dir;
  const fs::path db = dir / "lib.db";
  {
    ShapeLibrary lib = open_library(db, OpenMode::create);
    std::vector<ShapeWrite> writes;
    for (int i = 0; i < 200; ++i) writes.push_back(shape_write("s" + std::to_string(i), i));
    lib.add_or_update(writes);
  }
  const auto timed_open = [&](bool check) {
    OpenParams p;
    p.quick_check = check;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < 10; ++k) open_library(db, OpenMode::read_write, p);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 10;
  };
  const double with = timed_open(true), without = timed_open(false);
  std::printf("open of 200 shapes (%llu bytes): %.2f ms with quick_check, %.2f ms without\n",
              static_cast<unsigned long long>(fs::file_size(db)), 1e3 * with, 1e3 * without);
  EXPECT_LT(with, 0.05);
}

}  // namespace
}  // namespace reebshape::test
