// OBJ reader. tinyobjloader parses the faces, through its callback API (LoadObjWithCallback):
// it hands over each polygon whole, so add_polygon triangulates and the polygon map is ours,
// and it is about 4x faster than ObjReader (which copies every face into per-shape vectors:
// 0.14 s instead of 0.6-0.8 s for 1M faces on the development VM).
// A validating pass of ours runs first because tinyobjloader, as of 2.0.0rc10, accepts bad
// input silently: out-of-range indices only raise a warning naming the last line of the file,
// out-of-range relative indices not even that, non-numeric coordinates read as 0, "1a" reads as
// 1, faces with fewer than 3 vertices are dropped with a warning that names no line, polygons of
// more than 255 vertices get a wrapped size in ObjReader (num_face_vertices is unsigned char),
// and its number parser is not correctly rounded ("0.3" reads as 0.30000000000000004). So our
// pass checks every v and f line with precise line numbers, parses the positions with
// fast_float (exact round trips), and resolves the indices itself; tinyobjloader's faces must
// then agree with it, index for index.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#ifndef TINYOBJLOADER_USE_DOUBLE
#define TINYOBJLOADER_USE_DOUBLE
#endif
#include <tiny_obj_loader.h>

#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/text_scanner.hpp"
#include "reebshape/mesh/memory.hpp"

namespace reebshape {

namespace {

using io_detail::quote;
using io_detail::TextScanner;
using Status = TextScanner::Status;

// One number of a vertex reference: [+-]digits, at most 18 digits so that it fits in int64.
bool parse_ref_number(std::string_view t, std::size_t& i, std::int64_t& out) {
  bool negative = false;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) {
    negative = t[i] == '-';
    ++i;
  }
  const std::size_t start = i;
  std::int64_t x = 0;
  while (i < t.size() && io_detail::is_digit(t[i])) {
    if (i - start >= 18) return false;
    x = x * 10 + (t[i] - '0');
    ++i;
  }
  if (i == start) return false;
  out = negative ? -x : x;
  return true;
}

// "v", "v/vt", "v/vt/vn" or "v//vn", each a nonzero integer; absent ones are returned as 0.
bool parse_vertex_ref(std::string_view t, std::int64_t (&ref)[3]) {
  ref[0] = ref[1] = ref[2] = 0;
  std::size_t i = 0;
  if (!parse_ref_number(t, i, ref[0])) return false;
  if (i == t.size()) return true;
  if (t[i] != '/') return false;
  ++i;
  if (i < t.size() && t[i] == '/') {
    ++i;
    return parse_ref_number(t, i, ref[2]) && i == t.size() && ref[2] != 0;
  }
  if (!parse_ref_number(t, i, ref[1]) || ref[1] == 0) return false;
  if (i == t.size()) return true;
  if (t[i] != '/') return false;
  ++i;
  return parse_ref_number(t, i, ref[2]) && i == t.size() && ref[2] != 0;
}

// tinyobjloader reports "... line 12.)": keep the line number when there is one.
[[noreturn]] void throw_tinyobj(const std::string& name, const std::string& message) {
  std::string first = message.substr(0, message.find('\n'));
  while (!first.empty() && (first.back() == '\r' || first.back() == ' ' || first.back() == '.'))
    first.pop_back();
  const std::size_t at = first.find("line ");
  if (at != std::string::npos) {
    std::size_t i = at + 5;
    std::uint64_t line = 0;
    bool any = false;
    while (i < first.size() && io_detail::is_digit(first[i]) && line < (1ULL << 60)) {
      line = line * 10 + static_cast<std::uint64_t>(first[i] - '0');
      any = true;
      ++i;
    }
    if (any) throw_at_line(name, line, "tinyobjloader: " + first);
  }
  throw_input(name, "tinyobjloader: " + (first.empty() ? std::string("parse failed") : first));
}

[[noreturn]] void internal_error(const std::string& name, const std::string& what) {
  throw Error(
      fmt::format("{}: internal error: tinyobjloader disagrees with the OBJ pre-scan: {}", name, what));
}

// Receives tinyobjloader's faces: raw indices as written, checked against our resolution.
// Errors are recorded, not thrown: the callback runs inside tinyobjloader.
struct Faces {
  Faces(Mesh& m, const std::vector<std::uint32_t>& s, const std::vector<std::uint32_t>& c,
        const std::vector<std::uint32_t>& k)
      : mesh(m), sizes(s), corners(c), known_before(k) {}

  Mesh& mesh;
  const std::vector<std::uint32_t>& sizes;
  const std::vector<std::uint32_t>& corners;
  const std::vector<std::uint32_t>& known_before;
  std::size_t f = 0, c = 0;
  std::vector<std::uint32_t> ids;
  std::string problem;
  bool too_many_triangles = false;

  void add(const tinyobj::index_t* indices, int n) {
    if (!problem.empty()) return;
    if (f == sizes.size()) {
      problem = "more faces";
      return;
    }
    if (n < 0 || static_cast<std::size_t>(n) != sizes[f]) {
      problem = fmt::format("face {} has {} vertices instead of {}", f, n, sizes[f]);
      return;
    }
    ids.clear();
    for (int j = 0; j < n; ++j) {
      const std::int64_t raw = indices[j].vertex_index;
      const std::int64_t v = raw > 0 ? raw - 1 : static_cast<std::int64_t>(known_before[f]) + raw;
      if (v != corners[c + static_cast<std::size_t>(j)]) {
        problem = fmt::format("face {} vertex {} is {}, expected {}", f, j, v,
                              corners[c + static_cast<std::size_t>(j)]);
        return;
      }
      ids.push_back(static_cast<std::uint32_t>(v));
    }
    if (!io_detail::add_face(mesh, ids.data(), ids.size())) {
      too_many_triangles = true;
      problem = "more than 2^32 - 1 triangles";
      return;
    }
    c += static_cast<std::size_t>(n);
    ++f;
  }
};

}  // namespace

// Long (about 150 lines): one pass over the lines, whose branches per keyword share the counts,
// the reserved buffers and the forward references checked after the pass.
Mesh parse_obj(std::string_view bytes, const std::string& name) {
  TextScanner s(bytes, name, '#', /*only_space_tab=*/true);  // tinyobjloader splits on ' ' and '\t' only
  Mesh mesh;
  std::vector<std::uint32_t> face_sizes;
  std::vector<std::uint32_t> corners;       // our resolution of every face's vertex indices
  std::vector<std::uint32_t> known_before;  // per face, the vertices before it (relative indices)
  struct Forward {
    std::uint64_t face, line;
    std::int64_t index;
    int kind;
  };
  std::vector<Forward> forward;  // positive indices beyond the vertices read so far, checked at the end
  // The text handed to tinyobjloader: one line per input line (so that line numbers agree),
  // holding only the face lines, without trailing comments. Positions come from our pass.
  std::string tobj;
  // Every vertex and face has a line of its own: the line count bounds them. Reserving up front
  // (with huge pages) avoids regrowing these buffers, which costs more than the parsing.
  const std::size_t lines = static_cast<std::size_t>(std::count(bytes.begin(), bytes.end(), '\n') +
                                                     std::count(bytes.begin(), bytes.end(), '\r')) +
                            1;
  detail::reserve_huge(mesh.positions, lines);
  detail::reserve_huge(face_sizes, lines);
  detail::reserve_huge(known_before, lines);
  detail::reserve_huge(corners, std::min(bytes.size() / 2 + 1, 4 * lines));
  detail::reserve_string_huge(tobj, bytes.size() + lines);

  std::uint64_t face = 0;
  // Positions, texture coordinates and normals read so far: indices into each, tinyobjloader's ints.
  std::int64_t count[3] = {0, 0, 0};
  constexpr std::int64_t max_index = std::numeric_limits<std::int32_t>::max();
  struct Kind {
    const char* what;
    const char* element;
  };
  static constexpr Kind kinds[3] = {
      {"vertex", "vertex"}, {"texture coordinate", "texture coordinate"}, {"normal", "normal"}};
  while (s.skip_blanks(), !s.eof()) {
    const std::string_view keyword = s.token();
    if (keyword == "v") {
      const std::size_t i = mesh.positions.size();
      if (count[0] == max_index) s.fail("more than 2^31 - 1 vertices");
      double c[3];
      for (int k = 0; k < 3; ++k) {
        const Status st = s.read_double(c[k]);
        if (st == Status::end_of_line) s.fail(fmt::format("vertex {} has {} coordinates, expected 3", i, k));
        if (st == Status::bad) s.fail(fmt::format("vertex {}: {} is not a number", i, quote(s.bad_token())));
      }
      // An optional w or r g b colour: unused, but numeric.
      while (!s.at_line_end()) {
        double extra = 0;
        if (s.read_double(extra) == Status::bad) {
          s.fail(fmt::format("vertex {}: {} is not a number", i, quote(s.bad_token())));
        }
      }
      const Vec3 p{c[0], c[1], c[2]};
      if (!is_finite(p))
        s.fail(fmt::format("vertex {} has a non-finite coordinate ({}, {}, {})", i, p.x, p.y, p.z));
      mesh.positions.push_back(p);
      ++count[0];
      tobj += '\n';
    } else if (keyword == "vt" || keyword == "vn") {
      // Unused, but counted: faces may refer to them, relatively too.
      const int k = keyword == "vt" ? 1 : 2;
      if (count[k] == max_index) s.fail(fmt::format("more than 2^31 - 1 {}s", kinds[k].element));
      ++count[k];
      tobj += '\n';
    } else if (keyword == "f") {
      tobj += 'f';
      std::uint32_t n = 0;
      std::int64_t max_forward[3] = {0, 0, 0};
      while (!s.at_line_end()) {
        const std::string_view t = s.token();
        std::int64_t ref[3];
        if (!parse_vertex_ref(t, ref)) {
          s.fail(fmt::format(
              "face {}: {} is not a vertex reference (v, v/vt, v/vt/vn or v//vn, nonzero integers)", face,
              quote(t)));
        }
        if (ref[0] == 0) s.fail(fmt::format("face {} has vertex index 0 (OBJ indices start at 1)", face));
        for (int k = 0; k < 3; ++k) {
          const std::int64_t v = ref[k];
          if (v < 0 && count[k] + v < 0) {
            s.fail(fmt::format("face {} has relative {} index {} but only {} precede it", face, kinds[k].what,
                               v, io_detail::plural(static_cast<std::uint64_t>(count[k]), kinds[k].element)));
          }
          if (v > count[k]) {
            if (v > max_index)
              s.fail(fmt::format("face {} has {} index {}, beyond the 2^31 - 1 supported", face,
                                 kinds[k].what, v));
            if (v > max_forward[k]) max_forward[k] = v;
          }
        }
        if (n == std::numeric_limits<std::uint32_t>::max())
          s.fail(fmt::format("face {} has too many vertices", face));
        corners.push_back(static_cast<std::uint32_t>(ref[0] < 0 ? count[0] + ref[0] : ref[0] - 1));
        ++n;
        tobj += ' ';
        tobj += t;
      }
      if (n < 3) s.fail(fmt::format("face {} has {} vertices (a face needs at least 3)", face, n));
      for (int k = 0; k < 3; ++k) {
        if (max_forward[k] > 0) forward.push_back({face, s.line(), max_forward[k], k});
      }
      face_sizes.push_back(n);
      known_before.push_back(static_cast<std::uint32_t>(count[0]));
      ++face;
      tobj += '\n';
    } else {
      // Comments, groups, materials, lines, points: not needed. Being ignored, they would let
      // binary data pass for an OBJ file: control bytes are refused.
      const char* line_start = keyword.data();
      const std::string_view rest = s.rest_of_line();
      const std::string_view line(line_start,
                                  static_cast<std::size_t>(rest.data() + rest.size() - line_start));
      for (const char c : line) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 && c != '\t' && c != '\v' && c != '\f') {
          s.fail(fmt::format("control byte {} in a text line (is this a binary file?)",
                             quote(std::string_view(&c, 1))));
        }
      }
      tobj += '\n';
    }
    s.next_line();
  }
  const std::uint64_t nv = mesh.positions.size();
  for (const Forward& f : forward) {
    if (f.index <= count[f.kind]) continue;
    if (f.kind == 0) throw_at_line(name, f.line, io_detail::index_out_of_range(f.face, f.index, nv));
    throw_at_line(
        name, f.line,
        fmt::format("face {} has {} index {} but there are only {}", f.face, kinds[f.kind].what, f.index,
                    io_detail::plural(static_cast<std::uint64_t>(count[f.kind]), kinds[f.kind].element)));
  }

  Faces faces{mesh, face_sizes, corners, known_before};
  detail::reserve_huge(mesh.triangles, face_sizes.size());
  tinyobj::callback_t callback;
  callback.index_cb = [](void* user, tinyobj::index_t* indices, int n) {
    static_cast<Faces*>(user)->add(indices, n);
  };
  std::istringstream stream(std::move(tobj));
  std::string warning, error;
  const bool ok = tinyobj::LoadObjWithCallback(stream, callback, &faces, nullptr, &warning, &error);
  if (!ok || !error.empty()) throw_tinyobj(name, error);
  if (!warning.empty()) throw_tinyobj(name, warning);
  if (faces.too_many_triangles) throw_input(name, faces.problem);
  if (!faces.problem.empty()) internal_error(name, faces.problem);
  if (faces.f != face_sizes.size()) {
    internal_error(name, fmt::format("{} faces instead of {}", faces.f, face_sizes.size()));
  }
  return mesh;
}

}  // namespace reebshape
