/// \file
/// The binary form of a ShapeSignature as the shape library stores it (a BLOB per shape), and of
/// its D2 distribution alone (stored beside it so that a prefilter reads 256 bytes, not the whole).
///
/// Layout, version 1, little-endian whatever the host, no padding between fields:
/// ```
/// offset  size  field
///  0      4     magic "RSSG"
///  4      4     u32 version (1)
///  8      4     u32 flags (0; a reader of version 1 refuses any other)
/// 12      4     u32 node_count
/// 16      4     u32 chart_count
/// 20      4     u32 d2_count
/// 24      4     u32 faces
/// 28      4     u32 genus_loops
/// 32      8     f64 area
/// 40      8·n   f64 node_f[node_count]
///   then chart_count charts, each 44 + 4·bins bytes:
///         4·3   u32 arc, lower_node, upper_node
///         1+1+2 u8 kind (0 disk, 1 annulus, 2 other), u8 flags (bit 0: on_boundary), 2 zero bytes
///         8·3   f64 area_ratio, f_lower, f_upper
///         4     u32 bins
///         4·b   f32 distortion[bins]
///   then  4·d   f32 d2[d2_count]
///   then  4     u32 CRC-32 (zlib's) of every byte before it; the blob ends there.
/// ```
/// Doubles stay f64 and floats f32, as in the struct, so decode(encode(s)) == s bit for bit. The
/// checksum is what tells a database page overwritten by garbage from a signature when the page is
/// a blob's (SQLite checks its b-tree pages, not the payload of a row). The D2 blob is the f32
/// array and its CRC-32 (size / 4 − 1 values).
///
/// Inputs: a ShapeSignature (encode), bytes from the database or anywhere (decode).
/// Outputs: the bytes; the signature, which is safe to match: node_f has node_count values, every
/// chart's nodes are below node_count, every number is finite, the kind is known.
/// Throws: decode: InputError("signature blob: byte N: what") on anything malformed (a wrong magic,
/// a newer version, a checksum mismatch, a count larger than the bytes left, a non-finite value,
/// trailing bytes; the counts are checked against the buffer before anything is allocated). encode: Error when the
/// signature is inconsistent (node_f size, a chart's node out of range, a non-finite value).
/// Cost: linear in the signature (about 5 kB for 30 charts of 32 bins).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "reebshape/retrieval/signature.hpp"

namespace reebshape {

inline constexpr std::uint32_t kSignatureBlobVersion = 1;

/// The blob of a signature (layout above).
std::vector<std::uint8_t> encode_signature(const ShapeSignature& signature);
/// The signature of a blob; InputError("signature blob: byte N: what") if malformed.
ShapeSignature decode_signature(std::span<const std::uint8_t> bytes);

/// The D2 distribution as f32 little-endian values and their CRC-32.
std::vector<std::uint8_t> encode_d2(std::span<const float> d2);
/// InputError("d2 blob: byte N: what") when the size is not 4 (n + 1), the checksum differs or a
/// value is not finite.
std::vector<float> decode_d2(std::span<const std::uint8_t> bytes);

/// zlib's CRC-32 of the bytes (what the blobs end with; the fuzz target recomputes it).
std::uint32_t blob_checksum(std::span<const std::uint8_t> bytes);

}  // namespace reebshape
