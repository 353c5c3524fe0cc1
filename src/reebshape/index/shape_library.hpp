/// \file
/// The shape library: shape signatures (signature.hpp) kept in an SQLite database, so that a
/// collection is indexed once and queried many times (`reebshape index`). The schema and its
/// guarantees are in docs/retrieval.md ("The shape library").
///
/// Schema version 1 (PRAGMA application_id = kLibraryApplicationId, PRAGMA user_version = 1):
/// ```
/// meta(key TEXT PRIMARY KEY, value TEXT NOT NULL)
///   -- format = "reebshape.shape-library", schema_version = "1", signature_blob_version = "1",
///   -- signature_params = the SignatureParams as JSON (signature_params_json)
/// shapes(id TEXT PRIMARY KEY, class TEXT, path TEXT NOT NULL, content_hash TEXT NOT NULL,
///        faces INTEGER NOT NULL, charts INTEGER NOT NULL, seconds REAL NOT NULL, added TEXT NOT NULL)
/// signatures(id TEXT PRIMARY KEY REFERENCES shapes(id) ON DELETE CASCADE,
///            blob BLOB NOT NULL,  -- encode_signature
///            d2 BLOB NOT NULL)    -- encode_d2: read alone by a prefilter, through
/// signatures_d2 ON signatures(id, d2)  -- a covering index (a 3 kB row fills a page; the index
///                                      -- holds 15 D2 blobs a page)
/// ```
/// Safety: WAL journal, synchronous = NORMAL (a commit survives the process being killed; a power
/// loss may lose the last commits, never the database), a busy timeout; every write is one
/// transaction (BEGIN IMMEDIATE ... COMMIT), so a killed writer leaves what it committed and
/// nothing of what it did not. Readers run beside a writer (WAL).
///
/// Inputs: a database path and an OpenMode; records and signatures to write.
/// Outputs: ShapeLibrary (a move-only connection), its records, signatures and statistics.
/// Throws: InputError "DB: what" (one line) for a file that is not a shape library (not SQLite,
/// another application's database, an empty database opened for reading), a newer schema version,
/// a corrupt database (quick_check, or SQLITE_CORRUPT later), a malformed signature blob, a missing
/// file opened for reading; Error "DB: what" for any other SQLite failure (disk full, locked past
/// the busy timeout, I/O).
/// Cost: opening for writing runs PRAGMA quick_check (O(database size): 5 ms for 200 shapes, 90 ms
/// for 10,000); a read-only open does not (SQLite checks each page it reads, each blob its CRC-32);
/// a write is one transaction; load_signatures decodes in parallel; load_d2 reads 4 % of the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "reebshape/retrieval/ranking.hpp"
#include "reebshape/retrieval/signature.hpp"

namespace reebshape {

/// 'RSLB' ("reebshape library"), in the database header: tells our files from other SQLite files.
inline constexpr std::int32_t kLibraryApplicationId = 0x52534c42;
inline constexpr int kLibrarySchemaVersion = 1;
inline constexpr std::string_view kLibraryFormat = "reebshape.shape-library";

enum class OpenMode : std::uint8_t {
  create,      ///< open read-write, creating the library when the file is absent or empty
  read_write,  ///< the library must exist
  read_only,   ///< the library must exist; no writes (several readers and a writer may share it)
};

struct OpenParams {
  /// Recorded in a new library's meta table; an existing library keeps its own.
  SignatureParams signature;
  int busy_timeout_ms = 10'000;  ///< how long a write waits for another writer's transaction
  /// PRAGMA quick_check when opening an existing library for writing (never for reading).
  bool quick_check = true;
};

/// One row of `shapes`.
struct ShapeRecord {
  std::string id;            ///< the file's stem (mesh_stem)
  std::string cls;           ///< "" when none
  std::string path;          ///< the file as given when it was added
  std::string content_hash;  ///< content_hash() of the file's bytes
  std::uint32_t faces = 0;
  std::uint32_t charts = 0;
  double seconds = 0;  ///< reading the mesh and computing its signature
  std::string added;   ///< UTC time of the last add or update, ISO 8601 (set by the library)
};

/// A write of one shape: the record, and the signature unless only the record changes (class,
/// path) of a shape already in the library.
struct ShapeWrite {
  ShapeRecord record;
  std::optional<ShapeSignature> signature;
};

struct LibraryInfo {
  std::string path;
  int schema_version = 0;
  std::string signature_params;  ///< JSON text
  std::size_t shapes = 0;
  std::vector<std::pair<std::string, std::size_t>> classes;  ///< shapes per class ("" = none), by class
  std::uint64_t file_bytes = 0;  ///< the database file
  std::uint64_t wal_bytes = 0;   ///< its -wal file, when present
  std::uint64_t page_size = 0, pages = 0, free_pages = 0;
  std::uint64_t signature_bytes = 0;  ///< sum of the blob and d2 sizes
  double bytes_per_shape = 0;         ///< (pages − free pages) · page size / shapes
  std::string integrity;              ///< "ok", or the first message of PRAGMA integrity_check
};

class ShapeLibrary {
 public:
  ShapeLibrary(ShapeLibrary&&) noexcept;
  ShapeLibrary& operator=(ShapeLibrary&&) noexcept;
  ~ShapeLibrary();

  const std::string& path() const;
  bool read_only() const;
  /// The SignatureParams the library's signatures were computed with, as JSON text.
  const std::string& signature_params() const;

  std::size_t size() const;
  /// Every record, by id.
  std::vector<ShapeRecord> list() const;
  std::optional<ShapeRecord> find(std::string_view id) const;

  /// Inserts or replaces the shapes, in one transaction (all or nothing). A write without a
  /// signature updates the class and path of a shape already there (Error if it is not).
  void add_or_update(std::span<const ShapeWrite> writes);
  /// Removes the shapes (and their signatures) in one transaction; returns the ids that were there.
  std::vector<std::string> remove(std::span<const std::string> ids);

  /// Counts and sizes; `integrity_check` runs the full PRAGMA integrity_check.
  LibraryInfo info(bool integrity_check = true) const;

  /// Every shape's id, class and signature, by id.
  std::vector<ShapeEntry> load_signatures() const;
  /// Those of `ids`, in that order; ids not in the library are skipped.
  std::vector<ShapeEntry> load_signatures(std::span<const std::string> ids) const;
  /// Every shape with only signature.d2 filled (a prefilter's input), by id.
  std::vector<ShapeEntry> load_d2() const;

  struct Impl;

 private:
  explicit ShapeLibrary(std::unique_ptr<Impl> impl);
  friend ShapeLibrary open_library(const std::filesystem::path&, OpenMode, const OpenParams&);
  std::unique_ptr<Impl> impl_;
};

/// Opens (or creates) a library; see OpenMode and the Throws list above.
ShapeLibrary open_library(const std::filesystem::path& path, OpenMode mode, const OpenParams& params = {});

/// The parameters recorded in meta.signature_params: those that change a signature (field,
/// simplification, unfolding, bins, D2 sampling), as compact JSON text.
std::string signature_params_json(const SignatureParams& params);

/// InputError "DB: its signatures were computed with other parameters ..." unless `params` are
/// those of the library (a query or an add with other parameters would compare unlike signatures).
void require_same_params(const ShapeLibrary& library, const SignatureParams& params);

/// "fnv1a64:<16 hex digits>" of the bytes: the 64-bit FNV-1a hash (Fowler, Noll, Vo). It only has to
/// tell a changed file from the same one (not resist an adversary), which 64 bits do with a chance
/// of 2⁻⁶⁴ per change; ten lines, so no hashing library is needed.
std::string content_hash(std::span<const std::uint8_t> bytes);
std::string content_hash(std::string_view bytes);

}  // namespace reebshape
