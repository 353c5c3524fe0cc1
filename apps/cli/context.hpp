// What every subcommand of the CLI shares: verbosity, the logger, progress display.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include <spdlog/logger.h>

namespace reebshape::cli {

struct Context {
  bool quiet = false;
  int verbosity = 0;  ///< -v: timings of each step; -vv: debug
  std::shared_ptr<spdlog::logger> log;
};

/// Seconds since construction.
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// A progress bar on stderr, drawn only when stderr is a terminal and not --quiet, and only
/// once the work has lasted over a second (short jobs print nothing).
class Progress {
 public:
  Progress(const Context& ctx, std::string label, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Marks `done` units of `total` finished; `what` names the current item or step.
  void update(std::size_t done, const std::string& what = {});
  void finish();

 private:
  void draw(const std::string& what);

  bool enabled_;
  bool drawn_ = false;
  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  Stopwatch clock_;
};

/// Logs "step: 0.123 s" at info level (-v) and returns the seconds.
double log_step(const Context& ctx, const char* step, const Stopwatch& clock);

/// The evaluation commands' folder arguments: InputError "DIR: not a folder (what)" otherwise.
void require_folder(const std::string& dir, const char* what);
/// Model ids in the order of the benchmarks' tables: numeric ids numerically, others after them by name.
bool id_less(const std::string& a, const std::string& b);

}  // namespace reebshape::cli
