// PLY reader: ascii, binary_little_endian and binary_big_endian. Positions from the x, y, z
// properties of "vertex" (any numeric type, any position among other properties); faces from
// the vertex_indices (or vertex_index) list of "face", or from the strips of "tristrips".
// Every other property and element is skipped.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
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

enum class PlyType : std::uint8_t { i8, u8, i16, u16, i32, u32, i64, u64, f32, f64 };

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::i64:
    case PlyType::u64:
    case PlyType::f64:
      return 8;
  }
  return 1;
}

bool is_float_type(PlyType t) {
  return t == PlyType::f32 || t == PlyType::f64;
}

std::optional<PlyType> parse_type(std::string_view s) {
  struct Name {
    std::string_view name;
    PlyType type;
  };
  static constexpr Name names[] = {
      {"char", PlyType::i8},     {"int8", PlyType::i8},    {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},    {"short", PlyType::i16},  {"int16", PlyType::i16},
      {"ushort", PlyType::u16},  {"uint16", PlyType::u16}, {"int", PlyType::i32},
      {"int32", PlyType::i32},   {"uint", PlyType::u32},   {"uint32", PlyType::u32},
      {"int64", PlyType::i64},   {"uint64", PlyType::u64}, {"float", PlyType::f32},
      {"float32", PlyType::f32}, {"double", PlyType::f64}, {"float64", PlyType::f64},
  };
  for (const Name& n : names) {
    if (n.name == s) return n.type;
  }
  return std::nullopt;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::u8;  // the item type for lists
  bool is_list = false;
  PlyType count_type = PlyType::u8;
};

enum class Role { skip, vertex, face, tristrips };

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t line = 0;  // of its "element" header line
  std::vector<PlyProperty> properties;
  Role role = Role::skip;
  int x = -1, y = -1, z = -1;  // vertex: property indices of the coordinates
  int list = -1;               // face, tristrips: property index of the vertex index list
  bool fixed_size() const {
    for (const PlyProperty& p : properties) {
      if (p.is_list) return false;
    }
    return true;
  }
  // Bytes of the shortest binary row (lists empty).
  std::uint64_t min_binary_row() const {
    std::uint64_t n = 0;
    for (const PlyProperty& p : properties) n += type_size(p.is_list ? p.count_type : p.type);
    return n;
  }
};

enum class Encoding { ascii, little_endian, big_endian };

struct PlyHeader {
  Encoding encoding = Encoding::ascii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;
  std::uint64_t data_line = 1;
  int vertex = -1;  // element indices
  int face = -1;
};

// Names appear in messages, which must stay one printable line.
bool printable_name(std::string_view n) {
  for (const char c : n) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return false;
  }
  return !n.empty();
}

PlyHeader parse_header(std::string_view bytes, const std::string& name) {
  TextScanner s(bytes, name);
  if (!(bytes.starts_with("ply\n") || bytes.starts_with("ply\r"))) {
    s.fail(fmt::format("not a PLY file: it does not start with the line 'ply' but {}",
                       quote(bytes.substr(0, bytes.find_first_of("\r\n")))));
  }
  s.next_line();
  PlyHeader h;
  bool have_format = false;
  for (;;) {
    if (s.eof()) s.fail("file ends in the header (no end_header line)");
    const std::string_view keyword = s.token();
    if (keyword == "end_header") {
      if (!s.at_line_end()) s.fail(fmt::format("unexpected {} after end_header", quote(s.token())));
      if (!have_format) s.fail("the header has no format line");
      s.next_line();
      h.data_offset = s.offset();
      h.data_line = s.raw_line();
      break;
    }
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") {
      s.next_line();
      continue;
    }
    if (keyword == "format") {
      if (have_format) s.fail("second format line");
      const std::string_view enc = s.token();
      if (enc == "ascii") {
        h.encoding = Encoding::ascii;
      } else if (enc == "binary_little_endian") {
        h.encoding = Encoding::little_endian;
      } else if (enc == "binary_big_endian") {
        h.encoding = Encoding::big_endian;
      } else {
        s.fail(fmt::format("unknown PLY format {}", quote(enc)));
      }
      const std::string_view version = s.token();
      if (version != "1.0" && version != "1")
        s.fail(fmt::format("unsupported PLY version {}", quote(version)));
      if (!s.at_line_end()) s.fail(fmt::format("unexpected {} in the format line", quote(s.token())));
      have_format = true;
    } else if (keyword == "element") {
      PlyElement e;
      e.line = s.line();
      e.name = std::string(s.token());
      if (e.name.empty()) s.fail("element without a name");
      if (!printable_name(e.name)) s.fail(fmt::format("element name {} has control bytes", quote(e.name)));
      std::int64_t count = 0;
      const Status st = s.read_int(count);
      if (st == Status::end_of_line) s.fail(fmt::format("element {} has no row count", quote(e.name)));
      if (st == Status::bad) {
        s.fail(fmt::format("element {}: the row count {} is not an integer", quote(e.name),
                           quote(s.bad_token())));
      }
      if (count < 0) s.fail(fmt::format("element {} has a negative row count {}", quote(e.name), count));
      e.count = static_cast<std::uint64_t>(count);
      if (!s.at_line_end()) s.fail(fmt::format("unexpected {} after the element count", quote(s.token())));
      h.elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (h.elements.empty()) s.fail("property line before the first element line");
      PlyProperty p;
      std::string_view type = s.token();
      if (type == "list") {
        p.is_list = true;
        const std::string_view count_type = s.token();
        const auto ct = parse_type(count_type);
        if (!ct) s.fail(fmt::format("unknown property type {}", quote(count_type)));
        if (is_float_type(*ct))
          s.fail(fmt::format("list count type {} is not an integer type", quote(count_type)));
        p.count_type = *ct;
        type = s.token();
      }
      const auto t = parse_type(type);
      if (!t) s.fail(fmt::format("unknown property type {}", quote(type)));
      p.type = *t;
      p.name = std::string(s.token());
      if (p.name.empty()) s.fail("property without a name");
      if (!printable_name(p.name)) s.fail(fmt::format("property name {} has control bytes", quote(p.name)));
      if (!s.at_line_end()) s.fail(fmt::format("unexpected {} after the property name", quote(s.token())));
      h.elements.back().properties.push_back(std::move(p));
    } else {
      s.fail(fmt::format("unknown header keyword {}", quote(keyword)));
    }
    s.next_line();
  }

  // Roles, and the checks that need the whole header.
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    PlyElement& e = h.elements[i];
    const auto fail = [&](const std::string& what) { throw_at_line(name, e.line, what); };
    const auto find = [&](std::string_view prop) {
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        if (e.properties[k].name == prop) return static_cast<int>(k);
      }
      return -1;
    };
    if (e.name == "vertex") {
      if (h.vertex >= 0) fail("second 'vertex' element");
      h.vertex = static_cast<int>(i);
      e.role = Role::vertex;
      e.x = find("x");
      e.y = find("y");
      e.z = find("z");
      for (const char* c : {"x", "y", "z"}) {
        const int k = find(c);
        if (k < 0) fail(fmt::format("element 'vertex' has no property '{}'", c));
        if (e.properties[static_cast<std::size_t>(k)].is_list)
          fail(fmt::format("vertex property '{}' is a list", c));
      }
      if (e.count > std::numeric_limits<std::uint32_t>::max()) {
        fail(fmt::format("{} vertices are more than the 2^32 - 1 supported", e.count));
      }
    } else if (e.name == "face" || e.name == "tristrips") {
      const bool strips = e.name == "tristrips";
      if (!strips && h.face >= 0) fail("second 'face' element");
      int k = find("vertex_indices");
      if (k < 0) k = find("vertex_index");
      if (k < 0) fail(fmt::format("element '{}' has no 'vertex_indices' list", e.name));
      if (!e.properties[static_cast<std::size_t>(k)].is_list) {
        fail(fmt::format("property '{}' of element '{}' is not a list",
                         e.properties[static_cast<std::size_t>(k)].name, e.name));
      }
      e.list = k;
      e.role = strips ? Role::tristrips : Role::face;
      if (!strips) h.face = static_cast<int>(i);
      if (e.count > std::numeric_limits<std::uint32_t>::max()) {
        fail(fmt::format("{} faces are more than the 2^32 - 1 supported", e.count));
      }
    }
  }
  if (h.vertex < 0)
    throw_at_line(name, h.data_line > 1 ? h.data_line - 1 : 1, "the header has no 'vertex' element");

  // Refuse row counts that the data cannot hold, before anything is reserved for them.
  const std::uint64_t available = bytes.size() - h.data_offset;
  std::uint64_t used = 0;
  for (const PlyElement& e : h.elements) {
    // An ascii value takes at least a character and a separator; the last row may lack its newline.
    const std::uint64_t row = h.encoding == Encoding::ascii ? 2 * e.properties.size() : e.min_binary_row();
    const std::uint64_t left = available + (h.encoding == Encoding::ascii ? 1 : 0) - used;
    if (row > 0 && e.count > left / row) {
      throw_at_line(
          name, e.line,
          fmt::format("element '{}' declares {} rows but only {} of data are left for it (a row needs at "
                      "least {})",
                      e.name, e.count, io_detail::plural(left, "byte"), io_detail::plural(row, "byte")));
    }
    used += e.count * row;
  }
  return h;
}

// ---- binary ---------------------------------------------------------------------------------

template <class T>
T load(const unsigned char* p, bool swap) {
  if constexpr (sizeof(T) == 1) {
    T v;
    std::memcpy(&v, p, 1);
    return v;
  } else {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, p, sizeof u);
    if (swap) {
      if constexpr (sizeof(T) == 2) u = static_cast<U>(__builtin_bswap16(u));
      if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
      if constexpr (sizeof(T) == 8) u = __builtin_bswap64(u);
    }
    T v;
    std::memcpy(&v, &u, sizeof v);
    return v;
  }
}

double load_double(PlyType t, const unsigned char* p, bool swap) {
  switch (t) {
    case PlyType::i8:
      return load<std::int8_t>(p, swap);
    case PlyType::u8:
      return load<std::uint8_t>(p, swap);
    case PlyType::i16:
      return load<std::int16_t>(p, swap);
    case PlyType::u16:
      return load<std::uint16_t>(p, swap);
    case PlyType::i32:
      return load<std::int32_t>(p, swap);
    case PlyType::u32:
      return load<std::uint32_t>(p, swap);
    case PlyType::i64:
      return static_cast<double>(load<std::int64_t>(p, swap));
    case PlyType::u64:
      return static_cast<double>(load<std::uint64_t>(p, swap));
    case PlyType::f32:
      return load<float>(p, swap);
    case PlyType::f64:
      return load<double>(p, swap);
  }
  return 0;
}

// An integer-valued property (a list count or a vertex index) read as int64. Floating-point
// values must be integral; huge values saturate, which later range checks reject.
enum class IntValue { ok, not_integer };

std::int64_t saturate(double d) {
  constexpr double limit = 9.0e18;
  if (d >= limit) return std::numeric_limits<std::int64_t>::max();
  if (d <= -limit) return std::numeric_limits<std::int64_t>::min();
  return static_cast<std::int64_t>(d);
}

IntValue load_int(PlyType t, const unsigned char* p, bool swap, std::int64_t& out, double& as_double) {
  switch (t) {
    case PlyType::i8:
      out = load<std::int8_t>(p, swap);
      return IntValue::ok;
    case PlyType::u8:
      out = load<std::uint8_t>(p, swap);
      return IntValue::ok;
    case PlyType::i16:
      out = load<std::int16_t>(p, swap);
      return IntValue::ok;
    case PlyType::u16:
      out = load<std::uint16_t>(p, swap);
      return IntValue::ok;
    case PlyType::i32:
      out = load<std::int32_t>(p, swap);
      return IntValue::ok;
    case PlyType::u32:
      out = load<std::uint32_t>(p, swap);
      return IntValue::ok;
    case PlyType::i64:
      out = load<std::int64_t>(p, swap);
      return IntValue::ok;
    case PlyType::u64: {
      const std::uint64_t u = load<std::uint64_t>(p, swap);
      out = u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                ? std::numeric_limits<std::int64_t>::max()
                : static_cast<std::int64_t>(u);
      return IntValue::ok;
    }
    case PlyType::f32:
    case PlyType::f64: {
      const double d = t == PlyType::f32 ? static_cast<double>(load<float>(p, swap)) : load<double>(p, swap);
      as_double = d;
      if (!std::isfinite(d) || d != std::floor(d)) return IntValue::not_integer;
      out = saturate(d);
      return IntValue::ok;
    }
  }
  return IntValue::not_integer;
}

struct BinaryData {
  const unsigned char* base;  // start of the file
  std::size_t pos;            // offset from base
  std::size_t end;
  bool swap;
  const std::string& name;

  std::size_t left() const { return end - pos; }
  [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
    throw_at_byte(name, offset, what);
  }
};

// Walks one row of an element with list properties; calls on_list(k, count, count_offset) for each
// list, with d.pos at its first item.
// Leaves d.pos at the start of the next row.
template <class OnList>
void walk_row(BinaryData& d, const PlyElement& e, std::uint64_t row, OnList&& on_list) {
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const PlyProperty& p = e.properties[k];
    if (!p.is_list) {
      const std::size_t sz = type_size(p.type);
      if (d.left() < sz) d.fail(d.pos, fmt::format("file ends in {} {} of {}", e.name, row, e.count));
      d.pos += sz;
      continue;
    }
    const std::size_t csz = type_size(p.count_type);
    if (d.left() < csz) d.fail(d.pos, fmt::format("file ends in {} {} of {}", e.name, row, e.count));
    std::int64_t count = 0;
    double unused = 0;
    load_int(p.count_type, d.base + d.pos, d.swap, count, unused);
    if (count < 0) d.fail(d.pos, fmt::format("{} {} has a negative list length {}", e.name, row, count));
    const std::size_t count_offset = d.pos;
    d.pos += csz;
    const std::size_t isz = type_size(p.type);
    if (static_cast<std::uint64_t>(count) > d.left() / isz) {
      d.fail(count_offset, fmt::format("{} {} has a list of {} values but the file ends after {}", e.name,
                                       row, count, io_detail::plural(d.left(), "byte")));
    }
    on_list(k, static_cast<std::size_t>(count), count_offset);
    d.pos += static_cast<std::size_t>(count) * isz;
  }
}

void read_binary_vertices(BinaryData& d, const PlyElement& e, Mesh& mesh) {
  const auto& px = e.properties[static_cast<std::size_t>(e.x)];
  const auto& py = e.properties[static_cast<std::size_t>(e.y)];
  const auto& pz = e.properties[static_cast<std::size_t>(e.z)];
  detail::reserve_huge(mesh.positions, e.count);
  mesh.positions.resize(e.count);
  const auto check = [&](std::uint64_t i, std::size_t row_offset) {
    const Vec3& p = mesh.positions[i];
    if (!is_finite(p)) {
      d.fail(row_offset, fmt::format("vertex {} has a non-finite coordinate ({}, {}, {})", i, p.x, p.y, p.z));
    }
  };
  if (e.fixed_size()) {
    std::size_t stride = 0, ox = 0, oy = 0, oz = 0;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      if (static_cast<int>(k) == e.x) ox = stride;
      if (static_cast<int>(k) == e.y) oy = stride;
      if (static_cast<int>(k) == e.z) oz = stride;
      stride += type_size(e.properties[k].type);
    }
    if (e.count > d.left() / stride) {
      d.fail(d.pos, fmt::format("file ends in the vertices: {} of {} bytes are there ({} vertices of {})",
                                d.left(), e.count * stride, e.count, io_detail::plural(stride, "byte")));
    }
    const unsigned char* row = d.base + d.pos;
    const bool all_float = px.type == PlyType::f32 && py.type == PlyType::f32 && pz.type == PlyType::f32;
    const bool all_double = px.type == PlyType::f64 && py.type == PlyType::f64 && pz.type == PlyType::f64;
    // The common layouts get tight loops of fixed-size loads; the rest converts per value.
    if (all_float) {
      for (std::uint64_t i = 0; i < e.count; ++i, row += stride) {
        mesh.positions[i] = {load<float>(row + ox, d.swap), load<float>(row + oy, d.swap),
                             load<float>(row + oz, d.swap)};
      }
    } else if (all_double) {
      for (std::uint64_t i = 0; i < e.count; ++i, row += stride) {
        mesh.positions[i] = {load<double>(row + ox, d.swap), load<double>(row + oy, d.swap),
                             load<double>(row + oz, d.swap)};
      }
    } else {
      for (std::uint64_t i = 0; i < e.count; ++i, row += stride) {
        mesh.positions[i] = {load_double(px.type, row + ox, d.swap), load_double(py.type, row + oy, d.swap),
                             load_double(pz.type, row + oz, d.swap)};
      }
    }
    for (std::uint64_t i = 0; i < e.count; ++i) check(i, d.pos + i * stride);
    d.pos += e.count * stride;
    return;
  }
  for (std::uint64_t i = 0; i < e.count; ++i) {
    const std::size_t row_offset = d.pos;
    double c[3] = {0, 0, 0};
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (p.is_list) {
        // Lists never hold coordinates: skip with the generic walker, one property at a time.
        const std::size_t csz = type_size(p.count_type);
        if (d.left() < csz) d.fail(d.pos, fmt::format("file ends in vertex {} of {}", i, e.count));
        std::int64_t count = 0;
        double unused = 0;
        load_int(p.count_type, d.base + d.pos, d.swap, count, unused);
        if (count < 0) d.fail(d.pos, fmt::format("vertex {} has a negative list length {}", i, count));
        const std::size_t count_offset = d.pos;
        d.pos += csz;
        if (static_cast<std::uint64_t>(count) > d.left() / type_size(p.type)) {
          d.fail(count_offset, fmt::format("vertex {} has a list of {} values but the file ends after {}", i,
                                           count, io_detail::plural(d.left(), "byte")));
        }
        d.pos += static_cast<std::size_t>(count) * type_size(p.type);
        continue;
      }
      const std::size_t sz = type_size(p.type);
      if (d.left() < sz) d.fail(d.pos, fmt::format("file ends in vertex {} of {}", i, e.count));
      const int ki = static_cast<int>(k);
      if (ki == e.x || ki == e.y || ki == e.z) {
        c[ki == e.x ? 0 : ki == e.y ? 1 : 2] = load_double(p.type, d.base + d.pos, d.swap);
      }
      d.pos += sz;
    }
    mesh.positions[i] = {c[0], c[1], c[2]};
    check(i, row_offset);
  }
}

// The common face layout "property list uchar int|uint vertex_indices" alone: a tight loop.
bool read_binary_faces_fast(BinaryData& d, const PlyElement& e, Mesh& mesh, std::uint64_t nv) {
  if (e.properties.size() != 1) return false;
  const PlyProperty& p = e.properties[0];
  if (p.count_type != PlyType::u8 || (p.type != PlyType::i32 && p.type != PlyType::u32)) return false;
  std::uint32_t ids[255];
  for (std::uint64_t f = 0; f < e.count; ++f) {
    if (d.left() < 1) d.fail(d.pos, fmt::format("file ends in face {} of {}", f, e.count));
    const unsigned n = d.base[d.pos];
    if (n < 3) d.fail(d.pos, fmt::format("face {} has {} vertices (a face needs at least 3)", f, n));
    if (d.left() - 1 < 4 * std::size_t{n}) {
      d.fail(d.pos, fmt::format("face {} has {} vertices but the file ends after {}", f, n,
                                io_detail::plural(d.left() - 1, "byte")));
    }
    const unsigned char* q = d.base + d.pos + 1;
    for (unsigned j = 0; j < n; ++j) {
      const std::uint32_t u = load<std::uint32_t>(q + 4 * j, d.swap);
      if (p.type == PlyType::i32 && u > 0x7fffffffu) {
        d.fail(d.pos + 1 + 4 * j,
               fmt::format("face {} has negative vertex index {}", f, static_cast<std::int32_t>(u)));
      }
      if (u >= nv) d.fail(d.pos + 1 + 4 * j, io_detail::index_out_of_range(f, u, nv));
      ids[j] = u;
    }
    if (!io_detail::add_face(mesh, ids, n)) d.fail(d.pos, "more than 2^32 - 1 triangles");
    d.pos += 1 + 4 * std::size_t{n};
  }
  return true;
}

// A vertex index of a list; `strip_restart` accepts -1 (the tristrips separator) as UINT32_MAX.
std::uint32_t binary_index(BinaryData& d, const PlyProperty& p, std::size_t offset, std::uint64_t face,
                           std::uint64_t nv, bool strip_restart) {
  std::int64_t v = 0;
  double as_double = 0;
  if (load_int(p.type, d.base + offset, d.swap, v, as_double) != IntValue::ok) {
    d.fail(offset, fmt::format("face {} has vertex index {}, not an integer", face, as_double));
  }
  if (strip_restart && v == -1) return std::numeric_limits<std::uint32_t>::max();
  if (v < 0) d.fail(offset, fmt::format("face {} has negative vertex index {}", face, v));
  if (static_cast<std::uint64_t>(v) >= nv) d.fail(offset, io_detail::index_out_of_range(face, v, nv));
  return static_cast<std::uint32_t>(v);
}

// Triangles of a strip (restarts at UINT32_MAX); orientation alternates, degenerate ones are
// the strip's stitches and are dropped.
template <class Fail>
void add_strip(Mesh& mesh, const std::vector<std::uint32_t>& strip, Fail&& fail) {
  constexpr std::uint32_t restart = std::numeric_limits<std::uint32_t>::max();
  std::size_t start = 0;
  for (std::size_t i = 0; i <= strip.size(); ++i) {
    if (i < strip.size() && strip[i] != restart) continue;
    for (std::size_t j = start; j + 2 < i; ++j) {
      std::uint32_t t[3] = {strip[j], strip[j + 1], strip[j + 2]};
      if ((j - start) % 2 == 1) std::swap(t[0], t[1]);
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      if (!io_detail::add_face(mesh, t, 3)) fail();
    }
    start = i + 1;
  }
}

void read_binary(const PlyHeader& h, std::string_view bytes, const std::string& name, Mesh& mesh) {
  const bool file_big = h.encoding == Encoding::big_endian;
  BinaryData d{reinterpret_cast<const unsigned char*>(bytes.data()), h.data_offset, bytes.size(),
               file_big != (std::endian::native == std::endian::big), name};
  const std::uint64_t nv = h.elements[static_cast<std::size_t>(h.vertex)].count;
  std::vector<std::uint32_t> ids;
  for (const PlyElement& e : h.elements) {
    if (e.role == Role::vertex) {
      read_binary_vertices(d, e, mesh);
    } else if (e.role == Role::face) {
      detail::reserve_huge(mesh.triangles, mesh.triangles.size() + e.count);
      if (read_binary_faces_fast(d, e, mesh, nv)) continue;
      const PlyProperty& lp = e.properties[static_cast<std::size_t>(e.list)];
      for (std::uint64_t f = 0; f < e.count; ++f) {
        walk_row(d, e, f, [&](std::size_t k, std::size_t n, std::size_t count_offset) {
          if (static_cast<int>(k) != e.list) return;
          if (n < 3)
            d.fail(count_offset, fmt::format("face {} has {} vertices (a face needs at least 3)", f, n));
          ids.resize(n);
          const std::size_t first = d.pos, isz = type_size(lp.type);
          for (std::size_t j = 0; j < n; ++j) ids[j] = binary_index(d, lp, first + j * isz, f, nv, false);
          if (!io_detail::add_face(mesh, ids.data(), n)) d.fail(count_offset, "more than 2^32 - 1 triangles");
        });
      }
    } else if (e.role == Role::tristrips) {
      const PlyProperty& lp = e.properties[static_cast<std::size_t>(e.list)];
      for (std::uint64_t f = 0; f < e.count; ++f) {
        walk_row(d, e, f, [&](std::size_t k, std::size_t n, std::size_t count_offset) {
          if (static_cast<int>(k) != e.list) return;
          ids.resize(n);
          const std::size_t first = d.pos, isz = type_size(lp.type);
          for (std::size_t j = 0; j < n; ++j) ids[j] = binary_index(d, lp, first + j * isz, f, nv, true);
          add_strip(mesh, ids, [&] { d.fail(count_offset, "more than 2^32 - 1 triangles"); });
        });
      }
    } else if (e.fixed_size()) {
      const std::uint64_t row = e.min_binary_row();
      if (row > 0 && e.count > d.left() / row) {
        d.fail(d.pos, fmt::format("file ends in element '{}': it needs {} bytes, {} are left", e.name,
                                  e.count * row, d.left()));
      }
      d.pos += e.count * row;
    } else {
      for (std::uint64_t r = 0; r < e.count; ++r)
        walk_row(d, e, r, [](std::size_t, std::size_t, std::size_t) {});
    }
  }
  for (std::size_t i = d.pos; i < d.end; ++i) {
    const unsigned char c = d.base[i];
    if (c != '\n' && c != '\r' && c != ' ' && c != '\t') {
      d.fail(d.pos, fmt::format("{} of unexpected data after the last element",
                                io_detail::plural(d.end - d.pos, "byte")));
    }
  }
}

// ---- ascii ----------------------------------------------------------------------------------

void read_ascii(const PlyHeader& h, std::string_view bytes, const std::string& name, Mesh& mesh) {
  TextScanner s(bytes.substr(h.data_offset), name, 0, false, h.data_line);
  const std::uint64_t nv = h.elements[static_cast<std::size_t>(h.vertex)].count;
  std::vector<std::uint32_t> ids;
  for (const PlyElement& e : h.elements) {
    if (e.role == Role::vertex) {
      detail::reserve_huge(mesh.positions, e.count);
      mesh.positions.resize(e.count);
    }
    if (e.role == Role::face) detail::reserve_huge(mesh.triangles, mesh.triangles.size() + e.count);
    for (std::uint64_t r = 0; r < e.count; ++r) {
      if (!s.skip_empty_lines())
        s.fail(fmt::format("file ends after {} of the {} {} rows", r, e.count, quote(e.name)));
      double c[3] = {0, 0, 0};
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        const int ki = static_cast<int>(k);
        const auto missing = [&] {
          s.fail(fmt::format("{} {}: the line ends before property '{}'", e.name, r, p.name));
        };
        if (p.is_list) {
          std::int64_t n = 0;
          const Status st = s.read_int(n);
          if (st == Status::end_of_line) missing();
          if (st == Status::bad) {
            s.fail(fmt::format("{} {}: list length {} is not an integer", e.name, r, quote(s.bad_token())));
          }
          if (n < 0) s.fail(fmt::format("{} {} has a negative list length {}", e.name, r, n));
          const bool indices = ki == e.list && (e.role == Role::face || e.role == Role::tristrips);
          if (indices && e.role == Role::face && n < 3) {
            s.fail(fmt::format("face {} has {} vertices (a face needs at least 3)", r, n));
          }
          if (indices) ids.clear();
          for (std::int64_t j = 0; j < n; ++j) {
            std::int64_t v = 0;
            if (!indices || is_float_type(p.type)) {
              double value = 0;
              const Status sv = s.read_double(value);
              if (sv == Status::end_of_line) {
                s.fail(
                    fmt::format("{} {} declares {} list values but the line ends after {}", e.name, r, n, j));
              }
              if (sv == Status::bad)
                s.fail(fmt::format("{} {}: {} is not a number", e.name, r, quote(s.bad_token())));
              if (!indices) continue;
              if (!std::isfinite(value) || value != std::floor(value)) {
                s.fail(fmt::format("face {} has vertex index {}, not an integer", r, value));
              }
              v = saturate(value);
            } else {
              const Status sv = s.read_int(v);
              if (sv == Status::end_of_line) {
                s.fail(fmt::format("{} {} declares {} vertices but the line ends after {}", e.name, r, n, j));
              }
              if (sv == Status::bad) {
                s.fail(fmt::format("face {}: vertex index {} is not an integer", r, quote(s.bad_token())));
              }
            }
            if (e.role == Role::tristrips && v == -1) {
              ids.push_back(std::numeric_limits<std::uint32_t>::max());
              continue;
            }
            if (v < 0) s.fail(fmt::format("face {} has negative vertex index {}", r, v));
            if (static_cast<std::uint64_t>(v) >= nv) s.fail(io_detail::index_out_of_range(r, v, nv));
            ids.push_back(static_cast<std::uint32_t>(v));
          }
          if (indices && e.role == Role::face && !io_detail::add_face(mesh, ids.data(), ids.size())) {
            s.fail("more than 2^32 - 1 triangles");
          }
          if (indices && e.role == Role::tristrips)
            add_strip(mesh, ids, [&] { s.fail("more than 2^32 - 1 triangles"); });
          continue;
        }
        double value = 0;
        Status st;
        if (is_float_type(p.type)) {
          st = s.read_double(value);
        } else {
          std::int64_t iv = 0;
          st = s.read_int(iv);
          value = static_cast<double>(iv);
        }
        if (st == Status::end_of_line) missing();
        if (st == Status::bad) {
          s.fail(fmt::format("{} {}: property '{}' should be {} but is {}", e.name, r, p.name,
                             is_float_type(p.type) ? "a number" : "an integer", quote(s.bad_token())));
        }
        if (e.role == Role::vertex && (ki == e.x || ki == e.y || ki == e.z))
          c[ki == e.x ? 0 : ki == e.y ? 1 : 2] = value;
      }
      if (!s.at_line_end()) {
        s.fail(fmt::format("{} {} has more values than the {} properties declared in the header", e.name, r,
                           e.properties.size()));
      }
      if (e.role == Role::vertex) {
        const Vec3 p{c[0], c[1], c[2]};
        if (!is_finite(p))
          s.fail(fmt::format("vertex {} has a non-finite coordinate ({}, {}, {})", r, p.x, p.y, p.z));
        mesh.positions[r] = p;
      }
      s.next_line();
    }
  }
  if (s.skip_empty_lines()) s.fail(fmt::format("unexpected {} after the last element", quote(s.token())));
}

}  // namespace

Mesh parse_ply(std::string_view bytes, const std::string& name, MeshFormat* format) {
  const PlyHeader h = parse_header(bytes, name);
  Mesh mesh;
  if (h.encoding == Encoding::ascii) {
    read_ascii(h, bytes, name, mesh);
  } else {
    read_binary(h, bytes, name, mesh);
  }
  if (format != nullptr) {
    *format = h.encoding == Encoding::ascii           ? MeshFormat::ply_ascii
              : h.encoding == Encoding::little_endian ? MeshFormat::ply_binary_little_endian
                                                      : MeshFormat::ply_binary_big_endian;
  }
  return mesh;
}

}  // namespace reebshape
