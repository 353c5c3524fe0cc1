// The signature blob: bit-exact round trips (synthetic and computed signatures) and a clear
// InputError at the right byte for every kind of malformed blob.
#include <gtest/gtest.h>

#include <algorithm>

#include <bit>
#include <cstring>
#include <limits>

#include "index_test_util.hpp"
#include "reebshape/index/signature_blob.hpp"

namespace reebshape::test {
namespace {

/// The same floats bit for bit (memcmp would be handed null for empty vectors).
bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](float x, float y) { return std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y); });
}

void expect_same(const ShapeSignature& a, const ShapeSignature& b) {
  ASSERT_EQ(a.node_count, b.node_count);
  ASSERT_EQ(a.node_f.size(), b.node_f.size());
  for (std::size_t i = 0; i < a.node_f.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.node_f[i]), std::bit_cast<std::uint64_t>(b.node_f[i]));
  ASSERT_EQ(a.charts.size(), b.charts.size());
  for (std::size_t c = 0; c < a.charts.size(); ++c) {
    const ChartSignature &x = a.charts[c], &y = b.charts[c];
    EXPECT_EQ(x.arc, y.arc);
    EXPECT_EQ(x.lower_node, y.lower_node);
    EXPECT_EQ(x.upper_node, y.upper_node);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.on_boundary, y.on_boundary);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x.area_ratio), std::bit_cast<std::uint64_t>(y.area_ratio));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x.f_lower), std::bit_cast<std::uint64_t>(y.f_lower));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x.f_upper), std::bit_cast<std::uint64_t>(y.f_upper));
    ASSERT_EQ(x.distortion.size(), y.distortion.size());
    EXPECT_TRUE(same_bits(x.distortion, y.distortion));
  }
  ASSERT_EQ(a.d2.size(), b.d2.size());
  EXPECT_TRUE(same_bits(a.d2, b.d2));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.area), std::bit_cast<std::uint64_t>(b.area));
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.genus_loops, b.genus_loops);
}

std::vector<std::uint8_t> blob(std::uint64_t seed = 1) {
  return encode_signature(synthetic_signature(seed, 3, 4));
}

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

/// The checksum of an edited blob recomputed, so that the edit itself is what decode sees.
std::vector<std::uint8_t> resealed(std::vector<std::uint8_t> b) {
  put_u32(b, b.size() - 4, blob_checksum(std::span(b).first(b.size() - 4)));
  return b;
}

/// `b` with its checksum recomputed is refused at byte `at` for `what`.
void expect_bad(const std::vector<std::uint8_t>& b, const std::string& at, const std::string& what) {
  const std::vector<std::uint8_t> sealed = resealed(b);
  expect_input_error([&] { decode_signature(sealed); }, {"signature blob: byte " + at + ":", what});
}

TEST(SignatureBlob, RoundTripIsBitExact) {
  ShapeSignature s = synthetic_signature(7, 9, 32);
  s.node_f[1] = -0.0;
  s.node_f[2] = 5e-324;
  s.charts[2].distortion[0] = std::numeric_limits<float>::denorm_min();
  s.charts[3].distortion.clear();  // a chart may have no bins
  s.charts[4].kind = ChartKind::other;
  s.charts[5].lower_node = s.charts[5].upper_node = 0;
  s.genus_loops = 3;
  s.area = 1e300;
  const std::vector<std::uint8_t> b = encode_signature(s);
  EXPECT_EQ(b.size(), 40 + 8 * 10 + 9 * 44 + 4 * (8 * 32) + 4 * 64 + 4);
  EXPECT_EQ(std::memcmp(b.data(), "RSSG", 4), 0);
  EXPECT_EQ(b[4], 1);  // version, little-endian
  expect_same(decode_signature(b), s);
  // And the empty signature.
  expect_same(decode_signature(encode_signature(ShapeSignature{})), ShapeSignature{});
}

TEST(SignatureBlob, RoundTripOfComputedSignatures) {
  for (int k = 0; k < 3; ++k) {
    const ShapeSignature s = compute_shape_signature(small_shape(k));
    EXPECT_FALSE(s.charts.empty());
    const std::vector<std::uint8_t> b = encode_signature(s);
    expect_same(decode_signature(b), s);
    EXPECT_LT(b.size(), 40 + s.node_count * 8 + s.charts.size() * (44 + 4 * 32) + 4 * 64 + 5);
  }
}

TEST(SignatureBlob, EveryTruncationIsAnInputError) {
  const std::vector<std::uint8_t> b = blob();
  for (std::size_t n = 0; n < b.size(); ++n) {
    const std::vector<std::uint8_t> cut(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    expect_input_error([&] { decode_signature(cut); }, {"signature blob: byte "});
  }
}

TEST(SignatureBlob, DamageIsAChecksumMismatch) {
  // Any byte after the version changed (garbage on a database page): the checksum says so.
  const std::vector<std::uint8_t> good = blob();
  for (std::size_t at = 8; at < good.size(); at += 7) {
    std::vector<std::uint8_t> b = good;
    b[at] ^= 0x5a;
    expect_input_error([&] { decode_signature(b); },
                       {"signature blob: byte " + std::to_string(good.size() - 4) + ": checksum mismatch"});
  }
}

TEST(SignatureBlob, MalformedFieldsNameTheirByte) {
  std::vector<std::uint8_t> b = blob();
  b[0] = 'X';
  expect_bad(b, "0", "magic");
  std::vector<std::uint8_t> head = blob();
  head.resize(30);
  expect_input_error([&] { decode_signature(head); }, {"signature blob: byte 30: truncated"});

  b = blob();
  put_u32(b, 4, 2);
  expect_bad(b, "4", "version 2 is newer");
  put_u32(b, 4, 0);
  expect_bad(b, "4", "unknown version 0");

  b = blob();
  put_u32(b, 8, 1);
  expect_bad(b, "8", "flags");

  // Forged counts: refused before anything is allocated.
  b = blob();
  put_u32(b, 16, 0xffffffffu);
  expect_bad(b, "12", "need at least");
  b = blob();
  put_u32(b, 12, 0x7fffffffu);
  expect_bad(b, "12", "need at least");
  b = blob();
  put_u32(b, 20, 0x40000000u);
  expect_bad(b, "12", "need at least");

  // Chart 0 starts after the header and 4 node values.
  const std::size_t chart = 40 + 8 * 4;
  b = blob();
  put_u32(b, chart + 4, 9);
  expect_bad(b, std::to_string(chart + 4), "out of range");
  b = blob();
  b[chart + 12] = 3;
  expect_bad(b, std::to_string(chart + 12), "unknown chart kind 3");
  b = blob();
  b[chart + 13] = 2;
  expect_bad(b, std::to_string(chart + 13), "unknown chart flags 0x2");
  b = blob();
  b[chart + 14] = 1;
  expect_bad(b, std::to_string(chart + 14), "padding");
  b = blob();
  put_u32(b, chart + 40, 1000);
  expect_bad(b, std::to_string(chart + 40), "distortion bins");

  // A NaN node value, a NaN d2 value, a trailing byte.
  b = blob();
  put_u32(b, 40 + 8 + 4, 0x7ff80000u);
  expect_bad(b, "48", "node f is not finite");
  b = blob();
  put_u32(b, b.size() - 8, 0x7fc00000u);  // the last d2 value, before the checksum
  expect_bad(b, std::to_string(b.size() - 8), "d2 is not finite");
  b = blob();
  b.insert(b.end() - 4, 0);
  expect_bad(b, std::to_string(b.size() - 5), "1 trailing bytes");
}

TEST(SignatureBlob, EncodeRefusesInconsistentSignatures) {
  ShapeSignature s = synthetic_signature(3);
  s.node_f.pop_back();
  EXPECT_THROW(encode_signature(s), Error);
  s = synthetic_signature(3);
  s.charts[1].upper_node = s.node_count;
  EXPECT_THROW(encode_signature(s), Error);
  s = synthetic_signature(3);
  s.d2[5] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(encode_signature(s), Error);
}

TEST(D2Blob, RoundTripAndBadSizes) {
  const std::vector<float> d2 = synthetic_signature(5).d2;
  const std::vector<std::uint8_t> b = encode_d2(d2);
  EXPECT_EQ(b.size(), 4 * d2.size() + 4);
  EXPECT_EQ(decode_d2(b), d2);
  std::vector<std::uint8_t> odd = b;
  odd.pop_back();
  expect_input_error([&] { decode_d2(odd); }, {"d2 blob: byte 256:", "multiple of 4"});
  std::vector<std::uint8_t> damaged = b;
  damaged[17] ^= 1;
  expect_input_error([&] { decode_d2(damaged); }, {"d2 blob: byte 256:", "checksum mismatch"});
  std::vector<std::uint8_t> nan = b;
  put_u32(nan, 8, 0x7fc00000u);
  expect_input_error([&] { decode_d2(resealed(nan)); }, {"d2 blob: byte 8:", "not finite"});
  EXPECT_TRUE(decode_d2(encode_d2({})).empty());
  expect_input_error([&] { decode_d2({}); }, {"d2 blob: byte 0:"});
}

}  // namespace
}  // namespace reebshape::test
