/// \file
/// The one colour type of the library: pictures (render) and coloured mesh files (io) share it.
///
/// Inputs: none.
/// Outputs: Color, 8-bit sRGB.
/// Throws: nothing.
/// Cost: none (a type).
#pragma once

#include <array>
#include <cstdint>

namespace reebshape {

/// 8-bit sRGB: red, green, blue.
using Color = std::array<std::uint8_t, 3>;

}  // namespace reebshape
