#include "reebshape/index/signature_blob.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include <fmt/format.h>
#include <zlib.h>

#include "reebshape/common/error.hpp"

namespace reebshape {

namespace {
/// Bit 0 of a chart's flags byte: ChartSignature::on_boundary.
constexpr std::uint8_t kChartOnBoundary = 1;
}  // namespace
namespace {

constexpr std::uint8_t kMagic[4] = {'R', 'S', 'S', 'G'};
constexpr std::size_t kHeaderBytes = 40;  // up to and including `area`
constexpr std::size_t kChartFixedBytes = 44;

/// Little-endian writer: bytes by shifts, so the layout does not depend on the host.
class Writer {
 public:
  explicit Writer(std::size_t size) { out_.reserve(size); }
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  /// Appends the CRC-32 of everything written so far and returns the bytes.
  std::vector<std::uint8_t> take() {
    u32(blob_checksum(out_));
    return std::move(out_);
  }

 private:
  std::vector<std::uint8_t> out_;
};

/// Bounds-checked little-endian reader; every failure names the offset of the field read.
class Reader {
 public:
  Reader(std::span<const std::uint8_t> bytes, const char* name) : bytes_(bytes), name_(name), end_(bytes.size()) {}

  std::size_t offset() const { return pos_; }
  std::size_t left() const { return end_ - pos_; }
  /// Reads stop at `end` (the checksum after it is not a field).
  void limit(std::size_t end) { end_ = end; }
  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    throw_at_byte(name_, at, what);
  }
  void need(std::size_t n, const char* what) const {
    if (left() < n)
      fail(pos_, fmt::format("truncated: {} needs {} bytes, {} left", what, n, left()));
  }
  std::uint8_t u8(const char* what) {
    need(1, what);
    return bytes_[pos_++];
  }
  std::uint32_t u32(const char* what) {
    need(4, what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(bytes_[pos_ + i]) << (8 * i);
    pos_ += 4;
    return v;
  }
  std::uint64_t u64(const char* what) {
    need(8, what);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(bytes_[pos_ + i]) << (8 * i);
    pos_ += 8;
    return v;
  }
  float f32(const char* what) {
    const std::size_t at = pos_;
    const float v = std::bit_cast<float>(u32(what));
    if (!std::isfinite(v)) fail(at, fmt::format("{} is not finite", what));
    return v;
  }
  double f64(const char* what) {
    const std::size_t at = pos_;
    const double v = std::bit_cast<double>(u64(what));
    if (!std::isfinite(v)) fail(at, fmt::format("{} is not finite", what));
    return v;
  }
  /// A count of items of `item_bytes` each (at least): checked against the bytes left before any
  /// allocation, so a forged count cannot ask for gigabytes.
  std::uint32_t count(const char* what, std::size_t item_bytes) {
    const std::size_t at = pos_;
    const std::uint32_t n = u32(what);
    if (static_cast<std::uint64_t>(n) * item_bytes > left())
      fail(at, fmt::format("{} {} needs at least {} bytes, {} left", what, n,
                           static_cast<std::uint64_t>(n) * item_bytes, left()));
    return n;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  const char* name_;
  std::size_t end_;
  std::size_t pos_ = 0;
};

void require_finite(double v, const char* what) {
  if (!std::isfinite(v)) throw Error(fmt::format("signature to encode: {} is not finite", what));
}

}  // namespace

std::vector<std::uint8_t> encode_signature(const ShapeSignature& s) {
  if (s.node_f.size() != s.node_count)
    throw Error(fmt::format("signature to encode: {} node values for {} nodes", s.node_f.size(), s.node_count));
  std::size_t size = kHeaderBytes + 8 * s.node_f.size() + 4 * s.d2.size();
  for (const ChartSignature& c : s.charts) size += kChartFixedBytes + 4 * c.distortion.size();

  Writer w(size + 4);
  for (const std::uint8_t b : kMagic) w.u8(b);
  w.u32(kSignatureBlobVersion);
  w.u32(0);  // flags
  w.u32(s.node_count);
  w.u32(static_cast<std::uint32_t>(s.charts.size()));
  w.u32(static_cast<std::uint32_t>(s.d2.size()));
  w.u32(s.faces);
  w.u32(s.genus_loops);
  require_finite(s.area, "area");
  w.f64(s.area);
  for (const double f : s.node_f) {
    require_finite(f, "node f");
    w.f64(f);
  }
  for (const ChartSignature& c : s.charts) {
    if (c.lower_node >= s.node_count || c.upper_node >= s.node_count)
      throw Error(fmt::format("signature to encode: chart of arc {} has a node out of range", c.arc));
    w.u32(c.arc);
    w.u32(c.lower_node);
    w.u32(c.upper_node);
    w.u8(static_cast<std::uint8_t>(c.kind));
    w.u8(c.on_boundary ? kChartOnBoundary : 0);
    w.u8(0), w.u8(0);
    require_finite(c.area_ratio, "chart area ratio");
    require_finite(c.f_lower, "chart f");
    require_finite(c.f_upper, "chart f");
    w.f64(c.area_ratio);
    w.f64(c.f_lower);
    w.f64(c.f_upper);
    w.u32(static_cast<std::uint32_t>(c.distortion.size()));
    for (const float v : c.distortion) {
      require_finite(v, "chart distortion");
      w.f32(v);
    }
  }
  for (const float v : s.d2) {
    require_finite(v, "d2");
    w.f32(v);
  }
  return w.take();
}

ShapeSignature decode_signature(std::span<const std::uint8_t> bytes) {
  Reader r(bytes, "signature blob");
  if (bytes.size() < 4 || std::memcmp(bytes.data(), kMagic, 4) != 0)
    r.fail(0, "not a reebshape signature (no \"RSSG\" magic)");
  r.u32("magic");
  const std::size_t version_at = r.offset();
  const std::uint32_t version = r.u32("version");
  if (version != kSignatureBlobVersion)
    r.fail(version_at, version > kSignatureBlobVersion
                           ? fmt::format("version {} is newer than this build reads ({})", version,
                                         kSignatureBlobVersion)
                           : fmt::format("unknown version {}", version));
  // The checksum before the structure: garbage gets one clear message, not a random field's.
  if (bytes.size() < kHeaderBytes + 4)
    r.fail(bytes.size(), fmt::format("truncated: {} bytes, a signature needs at least {}", bytes.size(),
                                     kHeaderBytes + 4));
  const std::size_t body = bytes.size() - 4;
  const std::uint32_t stored = Reader(bytes.subspan(body), "signature blob").u32("checksum");
  if (const std::uint32_t computed = blob_checksum(bytes.first(body)); stored != computed)
    r.fail(body, fmt::format("checksum mismatch (stored {:08x}, computed {:08x}): a damaged blob", stored, computed));
  r.limit(body);
  const std::size_t flags_at = r.offset();
  if (const std::uint32_t flags = r.u32("flags"); flags != 0)
    r.fail(flags_at, fmt::format("unknown flags 0x{:x}", flags));

  ShapeSignature s;
  // Counts are read first and checked against the whole rest at their smallest size.
  s.node_count = r.u32("node count");
  const std::uint32_t chart_count = r.u32("chart count");
  const std::size_t d2_at = r.offset();
  const std::uint32_t d2_count = r.u32("d2 count");
  s.faces = r.u32("faces");
  s.genus_loops = r.u32("genus loops");
  s.area = r.f64("area");
  if (s.area < 0) r.fail(32, "negative area");
  const std::uint64_t minimum = 8ull * s.node_count + static_cast<std::uint64_t>(kChartFixedBytes) * chart_count +
                                4ull * d2_count;
  if (minimum > r.left())
    r.fail(12, fmt::format("{} nodes, {} charts and {} d2 bins need at least {} bytes, {} left", s.node_count,
                           chart_count, d2_count, minimum, r.left()));

  s.node_f.resize(s.node_count);
  for (double& f : s.node_f) f = r.f64("node f");
  s.charts.resize(chart_count);
  for (ChartSignature& c : s.charts) {
    const std::size_t at = r.offset();
    c.arc = r.u32("chart arc");
    c.lower_node = r.u32("chart lower node");
    c.upper_node = r.u32("chart upper node");
    if (c.lower_node >= s.node_count || c.upper_node >= s.node_count)
      r.fail(at + 4, fmt::format("chart node {} out of range ({} nodes)", std::max(c.lower_node, c.upper_node),
                                 s.node_count));
    const std::size_t kind_at = r.offset();
    const std::uint8_t kind = r.u8("chart kind");
    if (kind > static_cast<std::uint8_t>(ChartKind::other)) r.fail(kind_at, fmt::format("unknown chart kind {}", kind));
    c.kind = static_cast<ChartKind>(kind);
    const std::uint8_t chart_flags = r.u8("chart flags");
    if (chart_flags & ~kChartOnBoundary) r.fail(kind_at + 1, fmt::format("unknown chart flags 0x{:x}", chart_flags));
    c.on_boundary = chart_flags & kChartOnBoundary;
    for (int i = 0; i < 2; ++i)
      if (r.u8("padding") != 0) r.fail(kind_at + 2 + i, "padding byte is not 0");
    c.area_ratio = r.f64("chart area ratio");
    if (c.area_ratio < 0) r.fail(r.offset() - 8, "negative chart area ratio");
    c.f_lower = r.f64("chart f");
    c.f_upper = r.f64("chart f");
    // The d2 values still to come are owed their bytes too.
    const std::size_t bins_at = r.offset();
    const std::uint32_t bins = r.u32("distortion bins");
    if (4ull * bins + 4ull * d2_count > r.left())
      r.fail(bins_at, fmt::format("{} distortion bins need {} bytes, {} left", bins, 4ull * bins,
                                  r.left() >= 4ull * d2_count ? r.left() - 4ull * d2_count : 0));
    c.distortion.resize(bins);
    for (float& v : c.distortion) v = r.f32("chart distortion");
  }
  if (4ull * d2_count > r.left()) r.fail(d2_at, "d2 bins past the end");
  s.d2.resize(d2_count);
  for (float& v : s.d2) v = r.f32("d2");
  if (r.left() != 0) r.fail(r.offset(), fmt::format("{} trailing bytes", r.left()));
  return s;
}

std::vector<std::uint8_t> encode_d2(std::span<const float> d2) {
  Writer w(4 * d2.size() + 4);
  for (const float v : d2) {
    require_finite(v, "d2");
    w.f32(v);
  }
  return w.take();
}

std::vector<float> decode_d2(std::span<const std::uint8_t> bytes) {
  Reader r(bytes, "d2 blob");
  if (bytes.size() < 4 || bytes.size() % 4 != 0)
    r.fail(bytes.size() - bytes.size() % 4, "size is not a multiple of 4 (values and a checksum)");
  const std::size_t body = bytes.size() - 4;
  const std::uint32_t stored = Reader(bytes.subspan(body), "d2 blob").u32("checksum");
  if (const std::uint32_t computed = blob_checksum(bytes.first(body)); stored != computed)
    r.fail(body, fmt::format("checksum mismatch (stored {:08x}, computed {:08x}): a damaged blob", stored, computed));
  r.limit(body);
  std::vector<float> out(body / 4);
  for (float& v : out) v = r.f32("d2");
  return out;
}

std::uint32_t blob_checksum(std::span<const std::uint8_t> bytes) {
  // zlib's crc32 takes a uInt length: feed it in chunks (blobs are small, but the type is not).
  uLong crc = crc32(0L, Z_NULL, 0);
  while (!bytes.empty()) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), 1u << 30);
    crc = crc32(crc, bytes.data(), static_cast<uInt>(n));
    bytes = bytes.subspan(n);
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace reebshape
