// libFuzzer target: the shape library's signature and D2 blob decoders (index/signature_blob.hpp).
// Each input is decoded as it is and with its CRC-32 trailer recomputed (so that the fuzzer explores
// the structure behind the checksum, not only the checksum). A blob may only be refused with
// InputError("signature blob: byte N: ..." / "d2 blob: ..."), one line; a blob that decodes is
// canonical (encoding the signature gives back the same bytes) and safe to match: matching it
// against itself, by every method, must not fault.
#include <algorithm>
#include <vector>

#include "fuzz_common.hpp"
#include "reebshape/index/signature_blob.hpp"
#include "reebshape/retrieval/matching.hpp"

namespace {

using namespace reebshape;

void signature(const std::vector<std::uint8_t>& bytes) {
  try {
    const ShapeSignature s = decode_signature(bytes);
    if (encode_signature(s) != bytes) fuzz::bug("a decoded blob does not encode to the same bytes");
    if (s.charts.size() <= 64 && s.d2.size() <= 4096) {
      for (const MatchMethod m : {MatchMethod::reeb_pattern, MatchMethod::hungarian, MatchMethod::hba, MatchMethod::d2})
        (void)match_shapes(s, s, MatchParams{m, false});
    }
  } catch (const InputError& e) {
    fuzz::check_message(e, "signature blob");
  }
}

void d2(const std::vector<std::uint8_t>& bytes) {
  try {
    if (encode_d2(decode_d2(bytes)) != bytes) fuzz::bug("d2 blob round trip");
  } catch (const InputError& e) {
    fuzz::check_message(e, "d2 blob");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  signature(bytes);
  d2(bytes);
  if (size >= 4) {
    const std::uint32_t crc = blob_checksum(std::span(bytes).first(size - 4));
    for (int i = 0; i < 4; ++i) bytes[size - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
    signature(bytes);
    d2(bytes);
  }
  return 0;
}
