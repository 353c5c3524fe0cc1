#include "context.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"

namespace reebshape::cli {

Progress::Progress(const Context& ctx, std::string label, std::size_t total)
    : enabled_(!ctx.quiet && isatty(STDERR_FILENO) == 1), label_(std::move(label)), total_(total) {}

Progress::~Progress() {
  finish();
}

void Progress::update(std::size_t done, const std::string& what) {
  done_ = done;
  if (enabled_ && clock_.seconds() > 1.0) draw(what);
}

void Progress::draw(const std::string& what) {
  constexpr int kWidth = 30;
  const double frac = total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
  const int filled = static_cast<int>(frac * kWidth + 0.5);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::string item = what.size() > 40 ? "..." + what.substr(what.size() - 37) : what;
  std::fprintf(stderr, "\r\033[K%s [%s] %zu/%zu %.1fs %s", label_.c_str(), bar.c_str(), done_, total_,
               clock_.seconds(), item.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (drawn_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    drawn_ = false;
  }
  enabled_ = false;
}

double log_step(const Context& ctx, const char* step, const Stopwatch& clock) {
  const double s = clock.seconds();
  ctx.log->info("{}: {:.3f} s", step, s);
  return s;
}

void require_folder(const std::string& dir, const char* what) {
  if (!std::filesystem::is_directory(dir)) throw InputError(fmt::format("{}: not a folder ({})", dir, what));
}

bool id_less(const std::string& a, const std::string& b) {
  const auto numeric = [](const std::string& s) {
    return !s.empty() && s.size() < 10 &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  const bool na = numeric(a), nb = numeric(b);
  if (na != nb) return na;
  if (na) return std::stol(a) < std::stol(b);
  return a < b;
}

}  // namespace reebshape::cli
