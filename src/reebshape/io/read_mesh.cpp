#include "reebshape/io/read_mesh.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <optional>
#include <system_error>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/io/gzip.hpp"
#include "reebshape/io/mesh_extension.hpp"
#include "reebshape/io/text_scanner.hpp"
#include "reebshape/mesh/memory.hpp"

namespace reebshape {

namespace {

std::string errno_message(int e) {
  return std::generic_category().message(e);
}

struct FdGuard {
  int fd;
  ~FdGuard() { ::close(fd); }
};

std::string read_raw(const std::filesystem::path& path) {
  const std::string name = path.string();
  int fd = -1;
  do {
    fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) throw_input(name, "cannot open: " + errno_message(errno));
  FdGuard guard{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw_input(name, "cannot read: " + errno_message(errno));
  if (S_ISDIR(st.st_mode)) throw_input(name, "is a directory, not a file");
  std::string data;
  if (S_ISREG(st.st_mode) && st.st_size > 0) detail::resize_huge(data, static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  char probe[65536];
  for (;;) {
    // Fill the buffer sized by fstat, then probe for more (the file may have grown, or be a pipe).
    const bool into_data = got < data.size();
    char* dst = into_data ? data.data() + got : probe;
    const std::size_t room = into_data ? data.size() - got : sizeof probe;
    const ssize_t r = ::read(fd, dst, room);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw_input(name, "cannot read: " + errno_message(errno));
    }
    if (r == 0) break;
    if (into_data) {
      got += static_cast<std::size_t>(r);
    } else {
      data.append(probe, static_cast<std::size_t>(r));
      got = data.size();
    }
  }
  data.resize(got);
  return data;
}

}  // namespace

std::string_view format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::off:
      return "off";
    case MeshFormat::obj:
      return "obj";
    case MeshFormat::ply_ascii:
      return "ply-ascii";
    case MeshFormat::ply_binary_little_endian:
      return "ply-binary-le";
    case MeshFormat::ply_binary_big_endian:
      return "ply-binary-be";
    case MeshFormat::stl_ascii:
      return "stl-ascii";
    case MeshFormat::stl_binary:
      return "stl-binary";
  }
  return "unknown";
}

std::string read_file_bytes(const std::filesystem::path& path) {
  std::string raw = read_raw(path);
  if (!io_detail::has_gz_extension(path)) return raw;
  return gunzip(raw, path.string());
}

LoadedMesh read_mesh(const std::filesystem::path& path) {
  const std::string name = path.string();
  const io_detail::MeshExtension ext = io_detail::mesh_extension(path);
  if (ext.kind == io_detail::MeshKind::unknown) {
    throw_input(name,
                fmt::format("unknown mesh file extension {} (expected .off, .obj, .ply or .stl, optionally "
                            "followed by .gz)",
                            io_detail::quote(ext.text)));
  }
  const std::string bytes = read_file_bytes(path);
  LoadedMesh loaded;
  loaded.gzip = ext.gzip;
  switch (ext.kind) {
    case io_detail::MeshKind::off:
      loaded.mesh = parse_off(bytes, name);
      loaded.format = MeshFormat::off;
      break;
    case io_detail::MeshKind::obj:
      loaded.mesh = parse_obj(bytes, name);
      loaded.format = MeshFormat::obj;
      break;
    case io_detail::MeshKind::ply:
      loaded.mesh = parse_ply(bytes, name, &loaded.format);
      break;
    case io_detail::MeshKind::stl:
      loaded.mesh = parse_stl(bytes, name, &loaded.format);
      break;
    case io_detail::MeshKind::unknown:
      break;
  }
  return loaded;
}

bool is_mesh_path(const std::filesystem::path& path) {
  return io_detail::mesh_extension(path).kind != io_detail::MeshKind::unknown;
}

std::string mesh_stem(const std::filesystem::path& path) {
  std::filesystem::path p = path.filename();
  if (io_detail::has_gz_extension(p)) p = p.stem();
  return p.stem().string();
}

}  // namespace reebshape
