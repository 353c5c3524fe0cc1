#include "reebshape/io/write_mesh.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <system_error>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/io/gzip.hpp"
#include "reebshape/io/mesh_extension.hpp"
#include "reebshape/io/out_buffer.hpp"
#include "reebshape/io/text_scanner.hpp"

namespace reebshape {

namespace {

using io_detail::OutBuffer;

void check_attributes(const Mesh& mesh, const MeshAttributes& a) {
  const std::size_t nv = mesh.vertex_count(), nt = mesh.face_count();
  const auto check = [](std::size_t n, std::size_t expected, const char* what, const char* per) {
    if (n != 0 && n != expected)
      throw Error(fmt::format("cannot write the mesh: {} {} for {} {}", n, what, expected, per));
  };
  check(a.vertex_colors.size(), nv, "vertex colours", "vertices");
  check(a.vertex_scalar.size(), nv, "vertex scalar values", "vertices");
  check(a.face_colors.size(), nt, "face colours", "faces");
  check(a.face_labels.size(), nt, "face labels", "faces");
  if (!mesh.triangle_polygon.empty() && mesh.triangle_polygon.size() != nt) {
    throw Error(fmt::format("cannot write the mesh: its polygon map has {} entries for {} triangles",
                            mesh.triangle_polygon.size(), nt));
  }
  for (std::size_t i = 0; i < nv; ++i) {
    if (!is_finite(mesh.positions[i]))
      throw Error(fmt::format("cannot write the mesh: vertex {} is not finite", i));
  }
  for (std::size_t i = 0; i < a.vertex_scalar.size(); ++i) {
    if (!std::isfinite(a.vertex_scalar[i])) {
      throw Error(fmt::format("cannot write the mesh: the scalar of vertex {} is not finite", i));
    }
  }
  for (std::size_t t = 0; t < nt; ++t) {
    for (const std::uint32_t v : mesh.triangles[t]) {
      if (v >= nv)
        throw Error(fmt::format("cannot write the mesh: {}", io_detail::index_out_of_range(t, v, nv)));
    }
  }
}

// The faces to write: polygon p is made of triangles [first[p], first[p + 1]). Each polygon is
// the fan add_polygon made, so reading the file back rebuilds the same triangles and map.
struct Faces {
  std::vector<std::size_t> first;
  std::size_t count() const { return first.size() - 1; }
  std::size_t size(std::size_t p) const { return first[p + 1] - first[p] + 2; }
};

Faces faces_to_write(const Mesh& mesh, const MeshAttributes& a) {
  const std::size_t nt = mesh.face_count();
  Faces triangles;
  triangles.first.resize(nt + 1);
  for (std::size_t t = 0; t <= nt; ++t) triangles.first[t] = t;
  if (mesh.triangle_polygon.empty()) return triangles;
  Faces polygons;
  const auto& map = mesh.triangle_polygon;
  const auto& tri = mesh.triangles;
  for (std::size_t t = 0; t < nt; ++t) {
    if (t > 0 && map[t] == map[t - 1]) {
      // Same polygon: the fan continues from the same apex along the previous edge.
      const bool fan = tri[t][0] == tri[t - 1][0] && tri[t][1] == tri[t - 1][2];
      const bool same_colour = a.face_colors.empty() || a.face_colors[t] == a.face_colors[t - 1];
      const bool same_label = a.face_labels.empty() || a.face_labels[t] == a.face_labels[t - 1];
      if (!fan || !same_colour || !same_label) return triangles;
      continue;
    }
    if (map[t] != polygons.first.size()) return triangles;  // polygons numbered 0, 1, 2, ... in order
    polygons.first.push_back(t);
  }
  if (polygons.first.size() != mesh.polygon_count) return triangles;
  polygons.first.push_back(nt);
  return polygons;
}

template <class F>
void for_each_vertex_of(const Mesh& mesh, const Faces& faces, std::size_t p, F&& f) {
  const std::size_t t0 = faces.first[p];
  f(mesh.triangles[t0][0]);
  f(mesh.triangles[t0][1]);
  for (std::size_t t = t0; t < faces.first[p + 1]; ++t) f(mesh.triangles[t][2]);
}

// "x y z" in shortest round-trip form, as both text formats write positions.
void put_xyz(OutBuffer& out, const Vec3& p) {
  out.put_double(p.x);
  out.put(' ');
  out.put_double(p.y);
  out.put(' ');
  out.put_double(p.z);
}

void put_rgb_int(OutBuffer& out, const Color& c) {
  for (const std::uint8_t v : c) {
    out.put(' ');
    out.put_uint(v);
  }
}

template <class T>
void put_le(OutBuffer& out, T v) {
  if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
    auto u = std::bit_cast<std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>(v);
    if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(T) == 8) u = __builtin_bswap64(u);
    out.put_raw(u);
  } else {
    out.put_raw(v);
  }
}

std::string errno_message(int e) {
  return std::generic_category().message(e);
}

std::uint64_t random_suffix() {
  try {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  } catch (...) {
    // No entropy source: O_EXCL still makes the name safe, only collisions get likelier.
    return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  }
}

void encode_off_into(OutBuffer& out, const Mesh& mesh, const MeshAttributes& a) {
  check_attributes(mesh, a);
  const Faces faces = faces_to_write(mesh, a);
  out.put(a.vertex_colors.empty() ? "OFF\n" : "COFF\n");
  out.put_uint(mesh.vertex_count());
  out.put(' ');
  out.put_uint(faces.count());
  out.put(" 0\n");
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    put_xyz(out, mesh.positions[i]);
    if (!a.vertex_colors.empty()) {
      put_rgb_int(out, a.vertex_colors[i]);
      out.put(" 255");
    }
    out.put('\n');
  }
  for (std::size_t p = 0; p < faces.count(); ++p) {
    out.put_uint(faces.size(p));
    for_each_vertex_of(mesh, faces, p, [&](std::uint32_t v) {
      out.put(' ');
      out.put_uint(v);
    });
    if (!a.face_colors.empty()) {
      put_rgb_int(out, a.face_colors[faces.first[p]]);
      out.put(" 255");
    }
    out.put('\n');
  }
}

void encode_obj_into(OutBuffer& out, const Mesh& mesh, const MeshAttributes& a) {
  check_attributes(mesh, a);
  const Faces faces = faces_to_write(mesh, a);
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    out.put("v ");
    put_xyz(out, mesh.positions[i]);
    if (!a.vertex_colors.empty()) {
      for (const std::uint8_t c : a.vertex_colors[i]) {
        out.put(' ');
        out.put_double(c / 255.0);
      }
    }
    out.put('\n');
  }
  for (std::size_t p = 0; p < faces.count(); ++p) {
    out.put('f');
    for_each_vertex_of(mesh, faces, p, [&](std::uint32_t v) {
      out.put(' ');
      out.put_uint(std::uint64_t{v} + 1);
    });
    out.put('\n');
  }
}

void encode_ply_into(OutBuffer& out, const Mesh& mesh, const MeshAttributes& a) {
  check_attributes(mesh, a);
  const Faces faces = faces_to_write(mesh, a);
  std::size_t largest = 3;
  for (std::size_t p = 0; p < faces.count(); ++p) largest = std::max(largest, faces.size(p));
  const bool wide_count = largest > 255;
  const bool unsigned_index =
      mesh.vertex_count() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());

  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by reebshape\n";
  header += fmt::format("element vertex {}\nproperty double x\nproperty double y\nproperty double z\n",
                        mesh.vertex_count());
  if (!a.vertex_colors.empty()) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!a.vertex_scalar.empty()) header += "property double value\n";
  header += fmt::format("element face {}\nproperty list {} {} vertex_indices\n", faces.count(),
                        wide_count ? "uint" : "uchar", unsigned_index ? "uint" : "int");
  if (!a.face_colors.empty()) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!a.face_labels.empty()) header += "property int label\n";
  header += "end_header\n";

  out.put(header);
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const Vec3& p = mesh.positions[i];
    put_le(out, p.x);
    put_le(out, p.y);
    put_le(out, p.z);
    if (!a.vertex_colors.empty()) out.put_raw(a.vertex_colors[i]);
    if (!a.vertex_scalar.empty()) put_le(out, a.vertex_scalar[i]);
  }
  for (std::size_t p = 0; p < faces.count(); ++p) {
    if (wide_count) {
      put_le(out, static_cast<std::uint32_t>(faces.size(p)));
    } else {
      out.put_raw(static_cast<std::uint8_t>(faces.size(p)));
    }
    for_each_vertex_of(mesh, faces, p, [&](std::uint32_t v) { put_le(out, v); });
    const std::size_t t = faces.first[p];
    if (!a.face_colors.empty()) out.put_raw(a.face_colors[t]);
    if (!a.face_labels.empty()) put_le(out, a.face_labels[t]);
  }
}

// A first guess of the output size, so that the buffer rarely grows.
std::size_t size_guess(const Mesh& mesh, const MeshAttributes& a, bool binary) {
  if (binary) return 512 + mesh.vertex_count() * (24 + 3 + 8) + mesh.face_count() * (13 + 7);
  return 64 + mesh.vertex_count() * (a.vertex_colors.empty() ? 40 : 56) + mesh.face_count() * 24;
}

}  // namespace

std::string encode_off(const Mesh& mesh, const MeshAttributes& attributes) {
  OutBuffer out(size_guess(mesh, attributes, false));
  encode_off_into(out, mesh, attributes);
  return std::string(out.view());
}

std::string encode_obj(const Mesh& mesh, const MeshAttributes& attributes) {
  OutBuffer out(size_guess(mesh, attributes, false));
  encode_obj_into(out, mesh, attributes);
  return std::string(out.view());
}

std::string encode_ply(const Mesh& mesh, const MeshAttributes& attributes) {
  OutBuffer out(size_guess(mesh, attributes, true));
  encode_ply_into(out, mesh, attributes);
  return std::string(out.view());
}

void write_mesh(const std::filesystem::path& path, const Mesh& mesh, const MeshAttributes& attributes) {
  const io_detail::MeshExtension ext = io_detail::mesh_extension(path);
  OutBuffer out(size_guess(mesh, attributes, ext.kind == io_detail::MeshKind::ply));
  switch (ext.kind) {
    case io_detail::MeshKind::off:
      encode_off_into(out, mesh, attributes);
      break;
    case io_detail::MeshKind::obj:
      encode_obj_into(out, mesh, attributes);
      break;
    case io_detail::MeshKind::ply:
      encode_ply_into(out, mesh, attributes);
      break;
    case io_detail::MeshKind::stl:
    case io_detail::MeshKind::unknown:
      throw_input(path.string(),
                  fmt::format("cannot write meshes with the extension {} (use .off, .obj or .ply, "
                              "optionally followed by .gz)",
                              io_detail::quote(ext.text)));
  }
  // Level 1: several times faster than gzip's default 6, for output about 10% larger.
  if (ext.gzip) {
    write_file_atomically(path, gzip(out.view(), 1));
  } else {
    write_file_atomically(path, out.view());
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::string name = path.string();
  const std::string temp =
      fmt::format("{}.tmp-{}-{:016x}", name, static_cast<long>(::getpid()), random_suffix());
  const auto fail = [&](int e) { throw Error(fmt::format("cannot write {}: {}", name, errno_message(e))); };
  int fd = -1;
  do {
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) fail(errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const std::size_t chunk = std::min<std::size_t>(bytes.size() - done, std::size_t{1} << 30);
    const ssize_t r = ::write(fd, bytes.data() + done, chunk);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      const int e = r < 0 ? errno : EIO;
      ::close(fd);
      ::unlink(temp.c_str());
      fail(e);
    }
    done += static_cast<std::size_t>(r);
  }
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(temp.c_str());
    fail(e);
  }
  if (::rename(temp.c_str(), name.c_str()) != 0) {
    const int e = errno;
    ::unlink(temp.c_str());
    fail(e);
  }
}

}  // namespace reebshape
