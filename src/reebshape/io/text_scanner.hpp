/// \file
/// Internal to the io module: a line-aware cursor over a text buffer, number parsing with fast_float
/// and std::from_chars-like integer parsing, and helpers shared by the readers' error messages.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include <fast_float/fast_float.h>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/mesh.hpp"

namespace reebshape::io_detail {

/// A token as it may appear in a one-line error message: quoted, control bytes escaped, shortened.
std::string quote(std::string_view token);

/// "face 12 has vertex index 57 but there are only 40 vertices".
std::string index_out_of_range(std::uint64_t face, std::int64_t index, std::uint64_t vertex_count);

/// "N bytes", "1 byte": keeps messages grammatical.
std::string plural(std::uint64_t n, std::string_view word);

/// Fan-triangulates a polygon with add_polygon, refusing to overflow the 32-bit triangle ids.
/// Returns false (and adds nothing) when the mesh would exceed 2^32 - 1 triangles.
inline bool add_face(Mesh& mesh, const std::uint32_t* ids, std::size_t n) {
  constexpr std::size_t max_triangles = std::numeric_limits<std::uint32_t>::max();
  if (n < 3 || mesh.triangles.size() > max_triangles - (n - 2)) return false;
  add_polygon(mesh, ids, n);
  return true;
}

inline bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

/// Cursor over a text buffer. Lines end at "\n", "\r\n" or a lone "\r" (the convention of
/// tinyobjloader, so that OBJ line numbers agree). Blanks separate tokens within a line; a
/// comment character, when set, hides the rest of the line.
class TextScanner {
 public:
  enum class Status { ok, end_of_line, bad };

  TextScanner(std::string_view text, const std::string& name, char comment = 0, bool only_space_tab = false,
              std::uint64_t first_line = 1)
      : begin_(text.data()),
        p_(text.data()),
        end_(text.data() + text.size()),
        name_(name),
        line_(first_line),
        comment_(comment),
        has_comment_(comment != 0),
        only_space_tab_(only_space_tab) {}

  bool eof() const { return p_ == end_; }
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  const char* pos() const { return p_; }
  /// Moves back to a position returned by pos() on the current line.
  void rewind_to(const char* p) { p_ = p; }
  const std::string& name() const { return name_; }

  /// 1-based line of the cursor; at the end of a file that ends with a newline, the last line.
  std::uint64_t line() const {
    if (p_ == end_ && p_ != begin_ && (end_[-1] == '\n' || end_[-1] == '\r') && line_ > 1) return line_ - 1;
    return line_;
  }

  /// Lines ended so far, plus one: the line the cursor is on, even at the end of the buffer.
  std::uint64_t raw_line() const { return line_; }

  [[noreturn]] void fail(const std::string& what) const { throw_at_line(name_, line(), what); }

  bool is_blank(char c) const {
    return c == ' ' || c == '\t' || (!only_space_tab_ && (c == '\v' || c == '\f'));
  }
  bool is_line_end(char c) const { return c == '\n' || c == '\r' || (has_comment_ && c == comment_); }
  bool is_token_end(char c) const { return is_blank(c) || is_line_end(c); }

  void skip_blanks() {
    while (p_ != end_ && is_blank(*p_)) ++p_;
  }
  /// True when nothing but blanks (and a comment) remain on the current line.
  bool at_line_end() {
    skip_blanks();
    return p_ == end_ || is_line_end(*p_);
  }

  /// Skips the rest of the current line, comment included, and its terminator.
  void next_line() {
    while (p_ != end_ && *p_ != '\n' && *p_ != '\r') ++p_;
    if (p_ == end_) return;
    if (*p_ == '\r' && p_ + 1 != end_ && p_[1] == '\n') ++p_;
    ++p_;
    ++line_;
  }

  /// Skips blank and comment-only lines. Returns false at the end of the buffer.
  bool skip_empty_lines() {
    for (;;) {
      skip_blanks();
      if (p_ == end_) return false;
      if (!is_line_end(*p_)) return true;
      next_line();
    }
  }

  /// The next token of the current line (empty at the line end); the cursor moves past it.
  std::string_view token() {
    skip_blanks();
    const char* s = p_;
    while (p_ != end_ && !is_token_end(*p_)) ++p_;
    return {s, static_cast<std::size_t>(p_ - s)};
  }

  /// The rest of the current line, trimmed of blanks, without moving to the next line.
  std::string_view rest_of_line() {
    skip_blanks();
    const char* s = p_;
    while (p_ != end_ && *p_ != '\n' && *p_ != '\r') ++p_;
    const char* e = p_;
    while (e != s && is_blank(e[-1])) --e;
    return {s, static_cast<std::size_t>(e - s)};
  }

  /// The token that made the last read_* return Status::bad.
  std::string_view bad_token() const { return bad_; }

  /// A decimal floating-point number (fast_float, plus an optional leading '+'). The whole
  /// token must be the number; "nan" and "inf" are accepted here, finiteness is the caller's.
  Status read_double(double& value) {
    skip_blanks();
    if (p_ == end_ || is_line_end(*p_)) return Status::end_of_line;
    const char* q = p_;
    if (*q == '+' && q + 1 != end_ && q[1] != '-' && q[1] != '+') ++q;
    const auto r = fast_float::from_chars(q, end_, value);
    if (r.ec != std::errc() || (r.ptr != end_ && !is_token_end(*r.ptr))) return mark_bad();
    p_ = r.ptr;
    return Status::ok;
  }

  /// A decimal integer with optional sign that fits in int64.
  Status read_int(std::int64_t& value) {
    skip_blanks();
    if (p_ == end_ || is_line_end(*p_)) return Status::end_of_line;
    const char* q = p_;
    bool negative = false;
    if (*q == '+' || *q == '-') {
      negative = *q == '-';
      ++q;
    }
    const char* digits = q;
    std::uint64_t x = 0;
    // Magnitude limit: INT64_MAX, or INT64_MAX + 1 for negative numbers.
    const std::uint64_t limit =
        static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) + negative;
    while (q != end_ && is_digit(*q)) {
      const auto d = static_cast<std::uint64_t>(*q - '0');
      if (x > (limit - d) / 10) return mark_bad();
      x = x * 10 + d;
      ++q;
    }
    if (q == digits || (q != end_ && !is_token_end(*q))) return mark_bad();
    // Two's complement negation done in unsigned arithmetic, so INT64_MIN does not overflow.
    value = negative ? static_cast<std::int64_t>(~x + 1) : static_cast<std::int64_t>(x);
    p_ = q;
    return Status::ok;
  }

 private:
  Status mark_bad() {
    const char* s = p_;
    while (p_ != end_ && !is_token_end(*p_)) ++p_;
    bad_ = {s, static_cast<std::size_t>(p_ - s)};
    return Status::bad;
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  const std::string& name_;
  std::uint64_t line_;
  char comment_;
  bool has_comment_;
  bool only_space_tab_;
  std::string_view bad_;
};

}  // namespace reebshape::io_detail
