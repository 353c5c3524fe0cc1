// Helpers of the shape library tests: a scratch folder, synthetic signatures (no pipeline run),
// small meshes whose signatures take a few tens of milliseconds, and the one-line error check.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <string>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/retrieval/signature.hpp"

namespace reebshape::test {

namespace fs = std::filesystem;

/// A fresh folder under the build tree, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::path(REEBSHAPE_BINARY_DIR) / "scratch" /
            ("index-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  fs::path operator/(const std::string& name) const { return path_ / name; }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// A signature of a path graph of `charts` charts with pseudo-random attributes: valid for the
/// matchers (nodes and arcs consistent), every field set.
inline ShapeSignature synthetic_signature(std::uint64_t seed, std::uint32_t charts = 5, std::uint32_t bins = 32) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  ShapeSignature s;
  s.node_count = charts + 1;
  for (std::uint32_t n = 0; n <= charts; ++n) s.node_f.push_back(static_cast<double>(n) / charts);
  for (std::uint32_t c = 0; c < charts; ++c) {
    ChartSignature chart;
    chart.arc = c;
    chart.lower_node = c;
    chart.upper_node = c + 1;
    chart.kind = c == 0 || c + 1 == charts ? ChartKind::disk : ChartKind::annulus;
    chart.area_ratio = 1.0 / charts;
    chart.on_boundary = (seed + c) % 3 == 0;  // both values, for the blob round trips
    chart.f_lower = s.node_f[c];
    chart.f_upper = s.node_f[c + 1];
    for (std::uint32_t b = 0; b < bins; ++b) chart.distortion.push_back(static_cast<float>(u(rng) - 0.5));
    s.charts.push_back(std::move(chart));
  }
  float total = 0;
  for (int b = 0; b < 64; ++b) total += s.d2.emplace_back(static_cast<float>(u(rng)));
  for (float& v : s.d2) v /= total;
  s.area = 1 + u(rng);
  s.faces = 1000 + static_cast<std::uint32_t>(seed);
  s.genus_loops = 0;
  return s;
}

/// Small closed surfaces of different shapes, `k` = 0, 1, 2, ...
inline Mesh small_shape(int k) {
  switch (k % 3) {
    case 0: return make_capsule(0.5, 2.0 + 0.5 * (k / 3), 16, 12);
    case 1: return make_torus(24, 12, 1.0, 0.3 + 0.02 * (k / 3));
    default: return make_necked_capsule(0.5, 3.0 + 0.5 * (k / 3), 1.5, 0.4, 0.3, 20, 12);
  }
}

/// `f` throws InputError with one line containing every `parts`.
inline void expect_input_error(const std::function<void()>& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    for (const std::string& p : parts) EXPECT_NE(m.find(p), std::string::npos) << "\"" << p << "\" not in: " << m;
  }
}

}  // namespace reebshape::test
