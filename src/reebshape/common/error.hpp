/// \file
/// The one exception type of reebshape, Error, and its bad-input flavour, InputError.
///
/// Inputs: a message (and for the throw_* helpers a file and a line or byte offset).
/// Outputs: none; the helpers throw InputError with the CLI's one-line message.
/// Throws: InputError (throw_at_line, throw_at_byte, throw_input).
/// Cost: that of formatting the message.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace reebshape {

/// Any failure inside the library. The message is complete and meant for the user.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// The input (a file, a parameter) is malformed. The CLI maps it to exit code 2.
/// The message reads "FILE:LINE: what" or "FILE: byte OFFSET: what".
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(message) {}
};

/// "file:line: what" (line is 1-based).
[[noreturn]] void throw_at_line(const std::string& file, std::uint64_t line, const std::string& what);
/// "file: byte offset: what" (offset is 0-based).
[[noreturn]] void throw_at_byte(const std::string& file, std::uint64_t offset, const std::string& what);
/// "file: what".
[[noreturn]] void throw_input(const std::string& file, const std::string& what);

}  // namespace reebshape
