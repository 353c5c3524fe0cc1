/// \file
/// Adding mesh files to a shape library (`reebshape index add`): signatures computed in parallel
/// (a oneTBB pipeline in an arena of `jobs` threads), written in transactions of `batch` shapes as
/// they complete, so that a run killed mid-way keeps every batch it committed.
///
/// A mesh is identified by its file stem (the id) and the hash of its bytes (content_hash): a file
/// already in the library with the same bytes is not recomputed ("unchanged"; a new class or path
/// is still recorded), a changed file is recomputed and replaced ("updated"). A file that cannot
/// be read or has no usable face is reported ("failed", one line naming the file) and skipped; the
/// others are indexed.
///
/// Inputs: a library opened for writing, the mesh files (and their classes), AddParams.
/// Outputs: AddSummary (one outcome per file, in input order); the library's new rows.
/// Throws: InputError before anything is written when two files have the same id or the library's
/// signatures were computed with other parameters; Error (or InputError for a corrupt database)
/// when a write fails: batches committed before it stay.
/// Cost: one signature per new or changed file (the pipeline's field and graph, one solve per
/// chart), run `jobs` at a time; a hash (FNV-1a, about 1 GB/s) per file; one transaction per batch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "reebshape/index/shape_library.hpp"
#include "reebshape/retrieval/signature.hpp"

namespace reebshape {

struct MeshToAdd {
  std::filesystem::path path;
  std::optional<std::string> cls;  ///< nullopt: keep the class the library has ("" for a new shape)
};

enum class AddStatus : std::uint8_t { added, updated, unchanged, failed };
std::string_view add_status_name(AddStatus status);

struct AddOutcome {
  std::string id;    ///< mesh_stem of the path
  std::string path;  ///< absolute, as recorded
  AddStatus status = AddStatus::failed;
  bool record_changed = false;  ///< unchanged file whose class or path was updated
  bool input_error = false;     ///< failed on bad input (InputError), not an internal error
  std::string message;          ///< failed: one line naming the file
  std::uint32_t faces = 0, charts = 0;
  double seconds = 0;  ///< reading, hashing and the signature
};

struct AddParams {
  SignatureParams signature;
  int jobs = 0;             ///< signatures computed at once; 0 = the current arena's concurrency
  std::size_t batch = 8;    ///< shapes per transaction (at least 1)
  double batch_seconds = 2; ///< ... or fewer, once this long has passed since the last commit
};

/// Called on the calling thread's pipeline stage (one call at a time) as each file is done,
/// before its batch is committed: `done` of `total` files.
using AddObserver = std::function<void(const AddOutcome& outcome, std::size_t done, std::size_t total)>;

struct AddSummary {
  std::vector<AddOutcome> outcomes;  ///< in input order
  std::size_t added = 0, updated = 0, unchanged = 0, failed = 0;
  std::size_t transactions = 0;
  double seconds = 0;
};

AddSummary add_meshes(ShapeLibrary& library, std::span<const MeshToAdd> meshes, const AddParams& params = {},
                      const AddObserver& observer = {});

/// content_hash of a file's bytes as stored (not gunzipped). InputError "file: cannot open".
std::string file_content_hash(const std::filesystem::path& path);

}  // namespace reebshape
