// STL reader, ascii and binary. STL stores every triangle's corners, so identical coordinates
// are welded: vertex ids follow the order of first occurrence, equality is on the exact bit
// pattern (with -0.0 == 0.0).
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/text_scanner.hpp"
#include "reebshape/mesh/memory.hpp"

namespace reebshape {

namespace {

using io_detail::quote;
using io_detail::TextScanner;
using Status = TextScanner::Status;

// Open-addressing hash set of vertex ids, keyed by the positions they index.
class Welder {
 public:
  Welder(std::vector<Vec3>& positions, std::size_t expected) : positions_(positions) {
    std::size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    slots_.assign(capacity, empty);
  }

  /// The id of `p` (finite), added to the positions on first sight. Returns `empty` when the
  /// 32-bit ids are exhausted.
  std::uint32_t id(Vec3 p) {
    // Adding +0.0 turns -0.0 into +0.0 and leaves every other finite value unchanged.
    p = {p.x + 0.0, p.y + 0.0, p.z + 0.0};
    const std::uint64_t bx = std::bit_cast<std::uint64_t>(p.x);
    const std::uint64_t by = std::bit_cast<std::uint64_t>(p.y);
    const std::uint64_t bz = std::bit_cast<std::uint64_t>(p.z);
    std::size_t mask = slots_.size() - 1;
    std::size_t i = hash(bx, by, bz) & mask;
    for (;;) {
      const std::uint32_t s = slots_[i];
      if (s == empty) break;
      const Vec3& q = positions_[s];
      if (std::bit_cast<std::uint64_t>(q.x) == bx && std::bit_cast<std::uint64_t>(q.y) == by &&
          std::bit_cast<std::uint64_t>(q.z) == bz) {
        return s;
      }
      i = (i + 1) & mask;
    }
    if (positions_.size() >= empty) return empty;
    const auto id = static_cast<std::uint32_t>(positions_.size());
    positions_.push_back(p);
    slots_[i] = id;
    if (2 * positions_.size() > slots_.size()) grow();
    return id;
  }

  static constexpr std::uint32_t empty = std::numeric_limits<std::uint32_t>::max();

 private:
  static std::uint64_t hash(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
    std::uint64_t h = x * 0x9E3779B97F4A7C15ULL;
    h ^= std::rotl(y * 0xC2B2AE3D27D4EB4FULL, 21);
    h ^= std::rotl(z * 0x165667B19E3779F9ULL, 42);
    // splitmix64 finalizer
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ULL;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBULL;
    h ^= h >> 31;
    return h;
  }

  void grow() {
    std::vector<std::uint32_t> old(slots_.size() * 2, empty);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const std::uint32_t s : old) {
      if (s == empty) continue;
      const Vec3& q = positions_[s];
      std::size_t i = hash(std::bit_cast<std::uint64_t>(q.x), std::bit_cast<std::uint64_t>(q.y),
                           std::bit_cast<std::uint64_t>(q.z)) &
                      mask;
      while (slots_[i] != empty) i = (i + 1) & mask;
      slots_[i] = s;
    }
  }

  std::vector<Vec3>& positions_;
  std::vector<std::uint32_t> slots_;
};

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char c = a[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != b[i]) return false;
  }
  return true;
}

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\n' || bytes[i] == '\r'))
    ++i;
  if (bytes.size() - i < 5 || !iequals(bytes.substr(i, 5), "solid")) return false;
  i += 5;
  return i == bytes.size() || bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\n' || bytes[i] == '\r';
}

// Control bytes that no ascii STL contains but float data usually does.
bool looks_binary(std::string_view bytes) {
  const std::size_t n = bytes.size() < 4096 ? bytes.size() : 4096;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c < 0x09 || (c > 0x0d && c < 0x20)) return true;
  }
  return false;
}

Mesh parse_ascii(std::string_view bytes, const std::string& name) {
  TextScanner s(bytes, name);
  Mesh mesh;
  Welder welder(mesh.positions, bytes.size() / 200);
  const auto word = [&s]() -> std::string_view {
    if (!s.skip_empty_lines()) return {};
    return s.token();
  };
  const auto expect = [&](std::string_view keyword, std::uint64_t facet) {
    const std::string_view t = word();
    if (iequals(t, keyword)) return;
    if (t.empty()) s.fail(fmt::format("file ends in facet {}: expected '{}'", facet, keyword));
    s.fail(fmt::format("facet {}: expected '{}', found {}", facet, keyword, quote(t)));
  };
  std::vector<std::uint32_t> ids;
  std::uint64_t facet = 0;
  bool any_solid = false;
  for (;;) {
    std::string_view t = word();
    if (t.empty() && any_solid) break;
    if (!iequals(t, "solid")) {
      s.fail(t.empty() ? std::string("empty file") : fmt::format("expected 'solid', found {}", quote(t)));
    }
    any_solid = true;
    s.rest_of_line();  // the solid's name
    for (;;) {
      t = word();
      if (t.empty()) s.fail("file ends without 'endsolid'");
      if (iequals(t, "endsolid")) {
        s.rest_of_line();
        break;
      }
      if (!iequals(t, "facet")) s.fail(fmt::format("expected 'facet' or 'endsolid', found {}", quote(t)));
      // "facet normal nx ny nz": the normal is recomputed downstream, but it must be numeric.
      if (!s.at_line_end()) {
        const std::string_view n = s.token();
        if (!iequals(n, "normal"))
          s.fail(fmt::format("facet {}: expected 'normal', found {}", facet, quote(n)));
        for (int k = 0; k < 3; ++k) {
          double v = 0;
          const Status st = s.read_double(v);
          if (st == Status::end_of_line)
            s.fail(fmt::format("facet {}: the normal has {} components, expected 3", facet, k));
          if (st == Status::bad)
            s.fail(fmt::format("facet {}: {} is not a number", facet, quote(s.bad_token())));
        }
        if (!s.at_line_end())
          s.fail(fmt::format("facet {}: unexpected {} after the normal", facet, quote(s.token())));
      }
      expect("outer", facet);
      expect("loop", facet);
      ids.clear();
      for (;;) {
        t = word();
        if (iequals(t, "endloop")) break;
        if (!iequals(t, "vertex")) {
          if (t.empty()) s.fail(fmt::format("file ends in facet {}: expected 'vertex' or 'endloop'", facet));
          s.fail(fmt::format("facet {}: expected 'vertex' or 'endloop', found {}", facet, quote(t)));
        }
        double c[3];
        for (int k = 0; k < 3; ++k) {
          const Status st = s.read_double(c[k]);
          if (st == Status::end_of_line)
            s.fail(fmt::format("facet {}: a vertex has {} coordinates, expected 3", facet, k));
          if (st == Status::bad)
            s.fail(fmt::format("facet {}: {} is not a number", facet, quote(s.bad_token())));
        }
        if (!s.at_line_end())
          s.fail(fmt::format("facet {}: unexpected {} after a vertex", facet, quote(s.token())));
        const Vec3 p{c[0], c[1], c[2]};
        if (!is_finite(p))
          s.fail(fmt::format("facet {} has a non-finite vertex ({}, {}, {})", facet, p.x, p.y, p.z));
        const std::uint32_t id = welder.id(p);
        if (id == Welder::empty) s.fail("more than 2^32 - 1 distinct vertices");
        ids.push_back(id);
      }
      if (ids.size() < 3)
        s.fail(fmt::format("facet {} has {} vertices (a facet needs at least 3)", facet, ids.size()));
      expect("endfacet", facet);
      if (!io_detail::add_face(mesh, ids.data(), ids.size())) s.fail("more than 2^32 - 1 triangles");
      ++facet;
    }
  }
  return mesh;
}

Mesh parse_binary(std::string_view bytes, const std::string& name, std::uint32_t n) {
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data());
  Mesh mesh;
  detail::reserve_huge(mesh.triangles, n);
  // Closed meshes have about half as many vertices as triangles.
  detail::reserve_huge(mesh.positions, n / 2 + 3);
  Welder welder(mesh.positions, n / 2 + 3);
  const bool swap = std::endian::native == std::endian::big;
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t row = 84 + 50 * static_cast<std::size_t>(t);
    std::uint32_t ids[3];
    for (int v = 0; v < 3; ++v) {
      float c[3];
      for (int k = 0; k < 3; ++k) {
        std::uint32_t u;
        std::memcpy(&u, base + row + 12 + 12 * v + 4 * k, 4);
        if (swap) u = __builtin_bswap32(u);
        c[k] = std::bit_cast<float>(u);
      }
      const Vec3 p{c[0], c[1], c[2]};
      if (!is_finite(p)) {
        throw_at_byte(name, row + 12 + 12 * static_cast<std::size_t>(v),
                      fmt::format("triangle {} has a non-finite vertex ({}, {}, {})", t, p.x, p.y, p.z));
      }
      ids[v] = welder.id(p);
      if (ids[v] == Welder::empty) throw_at_byte(name, row, "more than 2^32 - 1 distinct vertices");
    }
    if (!io_detail::add_face(mesh, ids, 3)) throw_at_byte(name, row, "more than 2^32 - 1 triangles");
  }
  return mesh;
}

}  // namespace

Mesh parse_stl(std::string_view bytes, const std::string& name, MeshFormat* format) {
  const std::uint64_t size = bytes.size();
  std::uint32_t n = 0;
  if (size >= 84) {
    std::memcpy(&n, bytes.data() + 80, 4);
    if (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
    // The size test comes first: binary files may start with "solid" too.
    if (84 + 50 * static_cast<std::uint64_t>(n) == size) {
      if (format != nullptr) *format = MeshFormat::stl_binary;
      return parse_binary(bytes, name, n);
    }
  }
  const std::string binary_mismatch =
      fmt::format("binary STL header declares {} triangles (84 + 50 * {} = {} bytes) but the file has {}", n,
                  n, 84 + 50 * static_cast<std::uint64_t>(n), io_detail::plural(size, "byte"));
  if (starts_with_solid(bytes)) {
    if (size >= 84 && looks_binary(bytes)) throw_at_byte(name, 80, binary_mismatch);
    if (format != nullptr) *format = MeshFormat::stl_ascii;
    return parse_ascii(bytes, name);
  }
  if (size == 0) throw_at_byte(name, 0, "empty file");
  if (size < 84) {
    throw_at_byte(
        name, 0,
        fmt::format("not an STL file: it does not start with 'solid' and {} are too few for a binary STL "
                    "(at least 84)",
                    io_detail::plural(size, "byte")));
  }
  throw_at_byte(name, 80, binary_mismatch);
}

}  // namespace reebshape
