#include "reebshape/index/shape_library.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reebshape/common/error.hpp"
#include "reebshape/common/parallel.hpp"
#include "reebshape/index/signature_blob.hpp"
#include "reebshape/io/json_formats.hpp"

namespace reebshape {

namespace fs = std::filesystem;

/// The connection and what open_library read from meta. Only one thread uses it at a time.
struct ShapeLibrary::Impl {
  sqlite3* db = nullptr;
  std::string path;
  bool read_only = false;
  int busy_timeout_ms = 0;
  std::string params;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (db) sqlite3_close_v2(db);
  }

  /// One line naming the file: corruption is bad input (exit 2), the rest are failures.
  [[noreturn]] void fail(int rc, std::string_view what) const {
    std::string message = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    std::replace(message.begin(), message.end(), '\n', ' ');
    switch (rc & 0xff) {
      case SQLITE_CORRUPT:
      case SQLITE_NOTADB:
        throw InputError(fmt::format("{}: corrupt database ({}: {})", path, what, message));
      case SQLITE_CANTOPEN:
        throw InputError(fmt::format("{}: cannot open ({})", path, message));
      case SQLITE_BUSY:
      case SQLITE_LOCKED:
        throw Error(fmt::format("{}: locked by another process for over {} ms ({})", path, busy_timeout_ms, what));
      case SQLITE_READONLY:
        throw Error(fmt::format("{}: cannot write ({}: {})", path, what, message));
      case SQLITE_FULL:
        throw Error(fmt::format("{}: disk full ({})", path, what));
      default:
        throw Error(fmt::format("{}: sqlite: {} ({})", path, message, what));
    }
  }
  void exec(const char* sql) const {
    const int rc = sqlite3_exec(db, sql, nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) fail(rc, sql);
  }
};

namespace {

using Impl = ShapeLibrary::Impl;

/// A prepared statement, finalized on destruction.
class Statement {
 public:
  Statement(const Impl& db, std::string_view sql) : db_(db), sql_(sql) {
    const int rc = sqlite3_prepare_v2(db.db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr);
    if (rc != SQLITE_OK) db.fail(rc, sql_);
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt_); }

  Statement& bind(int i, std::string_view text) {
    return check(sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
  }
  /// "" binds NULL (no class).
  Statement& bind_or_null(int i, std::string_view text) {
    return text.empty() ? check(sqlite3_bind_null(stmt_, i)) : bind(i, text);
  }
  Statement& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(stmt_, i, v)); }
  Statement& bind(int i, double v) { return check(sqlite3_bind_double(stmt_, i, v)); }
  Statement& bind_blob(int i, std::span<const std::uint8_t> bytes) {
    // A zero-length blob would bind NULL with a null pointer: give it a valid one.
    static const std::uint8_t empty = 0;
    return check(sqlite3_bind_blob64(stmt_, i, bytes.empty() ? &empty : bytes.data(), bytes.size(),
                                     SQLITE_TRANSIENT));
  }

  /// True while there is a row.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    db_.fail(rc, sql_);
  }
  void run() {
    while (step()) {
    }
  }
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  std::string text(int col) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string();
  }
  std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  /// Valid until the next step.
  std::span<const std::uint8_t> blob(int col) const {
    const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, col));
    const int n = sqlite3_column_bytes(stmt_, col);
    return p ? std::span<const std::uint8_t>(p, static_cast<std::size_t>(n)) : std::span<const std::uint8_t>();
  }

 private:
  Statement& check(int rc) {
    if (rc != SQLITE_OK) db_.fail(rc, sql_);
    return *this;
  }
  const Impl& db_;
  std::string sql_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// BEGIN (IMMEDIATE for writes, so that the write lock is taken, or waited for, up front) and
/// ROLLBACK unless committed.
class Transaction {
 public:
  Transaction(const Impl& db, bool write) : db_(db) { db.exec(write ? "BEGIN IMMEDIATE" : "BEGIN"); }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction() {
    if (!done_) sqlite3_exec(db_.db, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    db_.exec("COMMIT");
    done_ = true;
  }

 private:
  const Impl& db_;
  bool done_ = false;
};

std::int64_t pragma_integer(const Impl& db, const char* sql) {
  Statement s(db, sql);
  return s.step() ? s.integer(0) : 0;
}

std::string pragma_text(const Impl& db, const char* sql) {
  Statement s(db, sql);
  return s.step() ? s.text(0) : std::string();
}

constexpr const char* kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE shapes(
  id TEXT PRIMARY KEY,
  class TEXT,
  path TEXT NOT NULL,
  content_hash TEXT NOT NULL,
  faces INTEGER NOT NULL,
  charts INTEGER NOT NULL,
  seconds REAL NOT NULL,
  added TEXT NOT NULL);
CREATE TABLE signatures(
  id TEXT PRIMARY KEY REFERENCES shapes(id) ON DELETE CASCADE,
  blob BLOB NOT NULL,
  d2 BLOB NOT NULL);
CREATE INDEX signatures_d2 ON signatures(id, d2);
)sql";

void create_schema(const Impl& db, const std::string& params) {
  db.exec(kSchema);
  Statement meta(db, "INSERT INTO meta(key, value) VALUES(?, ?)");
  const std::pair<const char*, std::string> rows[] = {
      {"format", std::string(kLibraryFormat)},
      {"schema_version", std::to_string(kLibrarySchemaVersion)},
      {"signature_blob_version", std::to_string(kSignatureBlobVersion)},
      {"signature_params", params}};
  for (const auto& [key, value] : rows) {
    meta.bind(1, std::string_view(key)).bind(2, std::string_view(value)).run();
    meta.reset();
  }
  db.exec(fmt::format("PRAGMA application_id = {}; PRAGMA user_version = {};", kLibraryApplicationId,
                      kLibrarySchemaVersion)
              .c_str());
}

/// What the first bytes of the file say: SQLite or not (before SQLite is asked anything, so that
/// a text file gets a clear message rather than "file is not a database" at the first query).
void require_sqlite_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", path));
  std::array<char, 16> head{};
  in.read(head.data(), head.size());
  if (in.gcount() < static_cast<std::streamsize>(head.size()) ||
      std::memcmp(head.data(), "SQLite format 3\0", 16) != 0)
    throw InputError(fmt::format("{}: not a reebshape shape library (not an SQLite database)", path));
}

ShapeRecord read_record(const Statement& s) {
  ShapeRecord r;
  r.id = s.text(0);
  r.cls = s.text(1);
  r.path = s.text(2);
  r.content_hash = s.text(3);
  r.faces = static_cast<std::uint32_t>(s.integer(4));
  r.charts = static_cast<std::uint32_t>(s.integer(5));
  r.seconds = s.real(6);
  r.added = s.text(7);
  return r;
}

constexpr const char* kRecordColumns = "id, class, path, content_hash, faces, charts, seconds, added";

/// Decodes blobs gathered from a query, in parallel; a bad blob names the file and the shape.
void decode_all(const Impl& db, std::vector<ShapeEntry>& entries, const std::vector<std::vector<std::uint8_t>>& blobs) {
  std::vector<std::string> errors(entries.size());
  detail::parallel_blocks(entries.size(), 16, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      try {
        entries[i].signature = decode_signature(blobs[i]);
      } catch (const InputError& e) {
        errors[i] = e.what();
      }
    }
  });
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (!errors[i].empty()) throw InputError(fmt::format("{}: shape {}: {}", db.path, entries[i].id, errors[i]));
}

}  // namespace

ShapeLibrary::ShapeLibrary(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ShapeLibrary::ShapeLibrary(ShapeLibrary&&) noexcept = default;
ShapeLibrary& ShapeLibrary::operator=(ShapeLibrary&&) noexcept = default;
ShapeLibrary::~ShapeLibrary() = default;

const std::string& ShapeLibrary::path() const {
  return impl_->path;
}
bool ShapeLibrary::read_only() const {
  return impl_->read_only;
}
const std::string& ShapeLibrary::signature_params() const {
  return impl_->params;
}

ShapeLibrary open_library(const fs::path& path, OpenMode mode, const OpenParams& params) {
  auto impl = std::make_unique<Impl>();
  Impl& db = *impl;
  db.path = path.string();
  db.read_only = mode == OpenMode::read_only;
  db.busy_timeout_ms = params.busy_timeout_ms;

  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (!exists && mode != OpenMode::create) throw InputError(fmt::format("{}: no such shape library", db.path));
  if (exists && fs::is_directory(path, ec)) throw InputError(fmt::format("{}: a folder, not a shape library", db.path));
  const bool empty_file = exists && fs::file_size(path, ec) == 0 && !ec;
  if (exists && !empty_file) require_sqlite_header(db.path);

  const int flags = mode == OpenMode::read_only ? SQLITE_OPEN_READONLY
                    : mode == OpenMode::create  ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE
                                                : SQLITE_OPEN_READWRITE;
  const int rc = sqlite3_open_v2(db.path.c_str(), &db.db, flags, nullptr);
  if (rc != SQLITE_OK) db.fail(rc, "open");
  sqlite3_extended_result_codes(db.db, 1);
  sqlite3_busy_timeout(db.db, params.busy_timeout_ms);
  db.exec("PRAGMA foreign_keys = ON");

  // Whose file it is, before anything is written to it.
  auto application_id = pragma_integer(db, "PRAGMA application_id");
  auto user_version = pragma_integer(db, "PRAGMA user_version");
  const auto is_empty = [&] { return pragma_integer(db, "SELECT count(*) FROM sqlite_master") == 0; };
  bool created = false;
  if (application_id == 0 && user_version == 0) {
    if (!is_empty())
      throw InputError(fmt::format("{}: not a reebshape shape library (an SQLite database of another application)",
                                   db.path));
    if (mode != OpenMode::create)
      throw InputError(fmt::format("{}: an empty database, not a shape library", db.path));
    db.exec("PRAGMA journal_mode = WAL");  // persistent: outside the transaction, before the first table
    Transaction t(db, true);
    // Another process may have created it while this one waited for the write lock.
    application_id = pragma_integer(db, "PRAGMA application_id");
    user_version = pragma_integer(db, "PRAGMA user_version");
    if (application_id == 0 && user_version == 0 && is_empty()) {
      create_schema(db, signature_params_json(params.signature));
      application_id = kLibraryApplicationId;
      user_version = kLibrarySchemaVersion;
      created = true;
    }
    t.commit();
  }
  if (application_id != kLibraryApplicationId)
    throw InputError(fmt::format("{}: not a reebshape shape library (SQLite application_id 0x{:08x})", db.path,
                                 static_cast<std::uint32_t>(application_id)));
  if (user_version > kLibrarySchemaVersion)
    throw InputError(fmt::format("{}: shape library schema version {} is newer than this build reads ({}): "
                                 "update reebshape",
                                 db.path, user_version, kLibrarySchemaVersion));
  if (user_version < 1) throw InputError(fmt::format("{}: shape library without a schema version", db.path));

  // Writers check the whole file before changing it; readers do not (a query would read every
  // page): SQLite checks each b-tree page it reads and every blob carries a checksum.
  if (!created && !db.read_only && params.quick_check) {
    const std::string check = pragma_text(db, "PRAGMA quick_check(1)");
    if (check != "ok") {
      std::string line = check;
      std::replace(line.begin(), line.end(), '\n', ' ');
      throw InputError(fmt::format("{}: corrupt database (quick_check: {})", db.path, line));
    }
  }
  if (pragma_integer(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                         "('meta', 'shapes', 'signatures')") != 3)
    throw InputError(fmt::format("{}: a shape library without its tables (meta, shapes, signatures)", db.path));
  {
    Statement s(db, "SELECT key, value FROM meta WHERE key IN ('format', 'signature_params')");
    std::string format;
    while (s.step()) (s.text(0) == "format" ? format : db.params) = s.text(1);
    if (format != kLibraryFormat)
      throw InputError(fmt::format("{}: meta.format is \"{}\", not \"{}\"", db.path, format, kLibraryFormat));
  }
  if (!db.read_only) {
    // A commit is durable against the process dying once it is in the WAL; NORMAL skips the fsync
    // of every commit (a power loss may lose the last ones, never the database's consistency).
    db.exec("PRAGMA journal_mode = WAL");
    db.exec("PRAGMA synchronous = NORMAL");
  }
  return ShapeLibrary(std::move(impl));
}

std::size_t ShapeLibrary::size() const {
  return static_cast<std::size_t>(pragma_integer(*impl_, "SELECT count(*) FROM shapes"));
}

std::vector<ShapeRecord> ShapeLibrary::list() const {
  Statement s(*impl_, fmt::format("SELECT {} FROM shapes ORDER BY id", kRecordColumns));
  std::vector<ShapeRecord> out;
  while (s.step()) out.push_back(read_record(s));
  return out;
}

std::optional<ShapeRecord> ShapeLibrary::find(std::string_view id) const {
  Statement s(*impl_, fmt::format("SELECT {} FROM shapes WHERE id = ?", kRecordColumns));
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_record(s);
}

void ShapeLibrary::add_or_update(std::span<const ShapeWrite> writes) {
  const Impl& db = *impl_;
  if (db.read_only) throw Error(fmt::format("{}: opened read-only", db.path));
  // Encoded before the transaction: a bad signature fails the batch before any lock is taken.
  std::vector<std::vector<std::uint8_t>> blobs(writes.size()), d2(writes.size());
  for (std::size_t i = 0; i < writes.size(); ++i) {
    if (!writes[i].signature) continue;
    blobs[i] = encode_signature(*writes[i].signature);
    d2[i] = encode_d2(writes[i].signature->d2);
  }
  Transaction t(db, true);
  Statement shape(db, R"sql(
    INSERT INTO shapes(id, class, path, content_hash, faces, charts, seconds, added)
    VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
    ON CONFLICT(id) DO UPDATE SET class = excluded.class, path = excluded.path,
      content_hash = excluded.content_hash, faces = excluded.faces, charts = excluded.charts,
      seconds = excluded.seconds, added = excluded.added)sql");
  Statement signature(db, R"sql(
    INSERT INTO signatures(id, blob, d2) VALUES(?1, ?2, ?3)
    ON CONFLICT(id) DO UPDATE SET blob = excluded.blob, d2 = excluded.d2)sql");
  Statement record(db, "UPDATE shapes SET class = ?2, path = ?3 WHERE id = ?1");
  for (std::size_t i = 0; i < writes.size(); ++i) {
    const ShapeRecord& r = writes[i].record;
    if (r.id.empty()) throw Error(fmt::format("{}: a shape without an id", db.path));
    if (writes[i].signature) {
      shape.bind(1, r.id).bind_or_null(2, r.cls).bind(3, r.path).bind(4, r.content_hash);
      shape.bind(5, static_cast<std::int64_t>(r.faces)).bind(6, static_cast<std::int64_t>(r.charts)).bind(7, r.seconds);
      shape.run();
      shape.reset();
      signature.bind(1, r.id).bind_blob(2, blobs[i]).bind_blob(3, d2[i]).run();
      signature.reset();
    } else {
      record.bind(1, r.id).bind_or_null(2, r.cls).bind(3, r.path).run();
      record.reset();
      if (sqlite3_changes(db.db) != 1) throw Error(fmt::format("{}: no shape {} to update", db.path, r.id));
    }
  }
  t.commit();
}

std::vector<std::string> ShapeLibrary::remove(std::span<const std::string> ids) {
  const Impl& db = *impl_;
  if (db.read_only) throw Error(fmt::format("{}: opened read-only", db.path));
  Transaction t(db, true);
  Statement s(db, "DELETE FROM shapes WHERE id = ?");
  std::vector<std::string> removed;
  for (const std::string& id : ids) {
    s.bind(1, id).run();
    s.reset();
    if (sqlite3_changes(db.db) > 0) removed.push_back(id);
  }
  t.commit();
  return removed;
}

LibraryInfo ShapeLibrary::info(bool integrity_check) const {
  const Impl& db = *impl_;
  LibraryInfo info;
  info.path = db.path;
  info.schema_version = static_cast<int>(pragma_integer(db, "PRAGMA user_version"));
  info.signature_params = db.params;
  {
    Transaction t(db, false);  // one snapshot for the counts
    info.shapes = size();
    Statement classes(db, "SELECT coalesce(class, ''), count(*) FROM shapes GROUP BY 1 ORDER BY 1");
    while (classes.step()) info.classes.emplace_back(classes.text(0), static_cast<std::size_t>(classes.integer(1)));
    info.signature_bytes = static_cast<std::uint64_t>(
        pragma_integer(db, "SELECT coalesce(sum(length(blob) + length(d2)), 0) FROM signatures"));
    info.page_size = static_cast<std::uint64_t>(pragma_integer(db, "PRAGMA page_size"));
    info.pages = static_cast<std::uint64_t>(pragma_integer(db, "PRAGMA page_count"));
    info.free_pages = static_cast<std::uint64_t>(pragma_integer(db, "PRAGMA freelist_count"));
    t.commit();
  }
  std::error_code ec;
  info.file_bytes = fs::file_size(db.path, ec);
  if (ec) info.file_bytes = 0;
  info.wal_bytes = fs::file_size(db.path + "-wal", ec);
  if (ec) info.wal_bytes = 0;
  if (info.shapes > 0)
    info.bytes_per_shape = static_cast<double>((info.pages - info.free_pages) * info.page_size) /
                           static_cast<double>(info.shapes);
  if (integrity_check) {
    Statement s(db, "PRAGMA integrity_check(1)");
    info.integrity = s.step() ? s.text(0) : std::string("ok");
    std::replace(info.integrity.begin(), info.integrity.end(), '\n', ' ');
  }
  return info;
}

std::vector<ShapeEntry> ShapeLibrary::load_signatures() const {
  const Impl& db = *impl_;
  Statement s(db, "SELECT shapes.id, coalesce(shapes.class, ''), signatures.blob FROM shapes "
                  "JOIN signatures ON signatures.id = shapes.id ORDER BY shapes.id");
  std::vector<ShapeEntry> entries;
  std::vector<std::vector<std::uint8_t>> blobs;
  while (s.step()) {
    entries.push_back({s.text(0), s.text(1), {}});
    const auto b = s.blob(2);
    blobs.emplace_back(b.begin(), b.end());
  }
  decode_all(db, entries, blobs);
  return entries;
}

std::vector<ShapeEntry> ShapeLibrary::load_signatures(std::span<const std::string> ids) const {
  const Impl& db = *impl_;
  Transaction t(db, false);
  Statement s(db, "SELECT shapes.id, coalesce(shapes.class, ''), signatures.blob FROM shapes "
                  "JOIN signatures ON signatures.id = shapes.id WHERE shapes.id = ?");
  std::vector<ShapeEntry> entries;
  std::vector<std::vector<std::uint8_t>> blobs;
  for (const std::string& id : ids) {
    s.bind(1, id);
    if (s.step()) {
      entries.push_back({s.text(0), s.text(1), {}});
      const auto b = s.blob(2);
      blobs.emplace_back(b.begin(), b.end());
    }
    s.reset();
  }
  t.commit();
  decode_all(db, entries, blobs);
  return entries;
}

std::vector<ShapeEntry> ShapeLibrary::load_d2() const {
  const Impl& db = *impl_;
  // A row of `signatures` (3 kB) fills most of a page, so reading its d2 column alone would still
  // read every page: the covering index (id, d2) holds the D2 blobs 15 to a page. Classes come
  // from `shapes` (small rows), merged by id in one snapshot.
  Transaction t(db, false);
  Statement d2(db, "SELECT id, d2 FROM signatures INDEXED BY signatures_d2 ORDER BY id");
  Statement classes(db, "SELECT id, coalesce(class, '') FROM shapes ORDER BY id");
  std::vector<ShapeEntry> entries;
  bool more = classes.step();
  while (d2.step()) {
    ShapeEntry e{d2.text(0), {}, {}};
    while (more && classes.text(0) < e.id) more = classes.step();
    if (more && classes.text(0) == e.id) e.cls = classes.text(1);
    try {
      e.signature.d2 = decode_d2(d2.blob(1));
    } catch (const InputError& error) {
      throw InputError(fmt::format("{}: shape {}: {}", db.path, e.id, error.what()));
    }
    entries.push_back(std::move(e));
  }
  t.commit();
  return entries;
}

std::string signature_params_json(const SignatureParams& params) {
  const PipelineParams& p = params.pipeline;
  const nlohmann::json j = {
      {"field", {{"name", field_kind_name(p.field.kind)}, {"parameters", field_parameters_json(p.field)}}},
      {"simplify",
       {{"persistence", p.simplify.persistence},
        {"min_area", p.simplify.min_area},
        {"loops", p.simplify.simplify_loops}}},
      {"unfold", unfolding_method_name(params.unfold.method)},
      {"distortion_bins", params.distortion_bins},
      {"d2_bins", params.d2_bins},
      {"d2_points", params.d2_points},
      {"d2_seed", params.d2_seed}};
  return j.dump();
}

void require_same_params(const ShapeLibrary& library, const SignatureParams& params) {
  const std::string mine = signature_params_json(params);
  if (library.signature_params() != mine)
    throw InputError(fmt::format("{}: its signatures were computed with other parameters ({}; this build uses {}): "
                                 "index into a new library",
                                 library.path(), library.signature_params(), mine));
}

std::string content_hash(std::span<const std::uint8_t> bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a offset basis and prime
  for (const std::uint8_t b : bytes) {
    h ^= b;
    h *= 0x100000001b3ull;
  }
  return fmt::format("fnv1a64:{:016x}", h);
}

std::string content_hash(std::string_view bytes) {
  return content_hash(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}

}  // namespace reebshape
