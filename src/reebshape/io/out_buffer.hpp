/// \file
/// Internal to the io module: an append-only byte buffer with fast number formatting
/// (std::to_chars: shortest round-trip form for doubles). Not zero-initialised, unlike std::string.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "reebshape/mesh/memory.hpp"

namespace reebshape::io_detail {

class OutBuffer {
 public:
  explicit OutBuffer(std::size_t size_hint = 0) { grow(size_hint < 256 ? 256 : size_hint); }

  void put(char c) {
    *room(1) = c;
    ++size_;
  }
  void put(std::string_view s) {
    std::memcpy(room(s.size()), s.data(), s.size());
    size_ += s.size();
  }
  void put_double(double v) { put_chars(v, 32); }
  void put_int(std::int64_t v) { put_chars(v, 24); }
  void put_uint(std::uint64_t v) { put_chars(v, 24); }
  /// Raw bytes of a trivially copyable value (callers byte-swap on big-endian hosts).
  template <class T>
  void put_raw(const T& v) {
    std::memcpy(room(sizeof v), &v, sizeof v);
    size_ += sizeof v;
  }

  std::string_view view() const { return {data_.get(), size_}; }

 private:
  char* room(std::size_t n) {
    if (capacity_ - size_ < n) grow(2 * capacity_ + n);
    return data_.get() + size_;
  }
  void grow(std::size_t capacity) {
    std::unique_ptr<char[]> bigger(new char[capacity]);  // default-initialised: no zeroing pass
    detail::advise_huge_pages(bigger.get(), capacity);
    if (size_ > 0) std::memcpy(bigger.get(), data_.get(), size_);
    data_ = std::move(bigger);
    capacity_ = capacity;
  }
  template <class T>
  void put_chars(T v, std::size_t max_len) {
    char* p = room(max_len);
    const auto r = std::to_chars(p, p + max_len, v);
    size_ = static_cast<std::size_t>(r.ptr - data_.get());
  }

  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace reebshape::io_detail
