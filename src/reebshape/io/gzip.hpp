/// \file
/// Internal to the io module (its readers and writers; tests and fuzz targets call it too): gzip
/// streams (RFC 1952) in memory, through zlib.
#pragma once

#include <string>
#include <string_view>

namespace reebshape {

/// Decompresses a gzip stream, possibly of several members (as `cat a.gz b.gz` makes); trailing
/// zero padding is ignored. Throws InputError "name: byte OFFSET: what" (offset in the
/// compressed data) when the data is not gzip, corrupt or truncated.
std::string gunzip(std::string_view compressed, const std::string& name);

/// Compresses into a single gzip member. Throws Error if zlib fails.
std::string gzip(std::string_view data, int level = 6);

}  // namespace reebshape
