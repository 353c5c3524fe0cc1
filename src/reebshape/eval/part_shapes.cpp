#include "reebshape/eval/part_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/marching_tetrahedra.hpp"

namespace reebshape {
namespace {

void require(bool ok, const char* what) {
  if (!ok) throw Error(what);
}

// One digit of the hand: a straight axis from `base` along `dir` through three phalanges.
struct Digit {
  Vec3 base, dir;
  double length[3];
};

constexpr double kFingerRadius = 0.12;
constexpr double kJointDepth = 0.25, kJointWidth = 0.05;
constexpr double kPalmHalfX = 0.48, kPalmHalfY = 0.4, kPalmRound = 0.15;

const std::vector<Digit>& hand_digits() {
  static const std::vector<Digit> digits = [] {
    const auto finger = [](double x, double degrees, double len) {
      const double a = degrees * std::numbers::pi / 180;
      return Digit{{x, kPalmHalfY, 0}, {std::sin(a), std::cos(a), 0}, {0.45 * len, 0.3 * len, 0.25 * len}};
    };
    return std::vector<Digit>{
        // The thumb leaves the palm's side at about 42 degrees above -x; its first segment (the
        // metacarpal) starts inside the palm, so its first joint is well outside it.
        {{-0.4, -0.25, 0}, normalized(Vec3{-1, 0.9, 0}), {0.5, 0.25, 0.22}},
        finger(-0.48, -12, 0.95),
        finger(-0.16, -4, 1.0),
        finger(0.16, 4, 0.95),
        finger(0.48, 12, 0.8),
    };
  }();
  return digits;
}

// Polynomial smooth minimum (Quilez): blends within |a - b| < k, by at most k / 4.
double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k / 4;
}

double palm_sdf(Vec3 p) {  // the distance to the rectangle in z = 0, minus the rounding
  const double qx = std::max(std::abs(p.x) - kPalmHalfX, 0.0), qy = std::max(std::abs(p.y) - kPalmHalfY, 0.0);
  return std::sqrt(qx * qx + qy * qy + p.z * p.z) - kPalmRound;
}

double digit_sdf(const Digit& d, Vec3 p) {
  const double total = d.length[0] + d.length[1] + d.length[2];
  const double s = std::clamp(dot(p - d.base, d.dir), 0.0, total);
  double dip = 0;
  for (const double joint : {d.length[0], d.length[0] + d.length[1]}) {
    const double u = (s - joint) / kJointWidth;
    dip += std::exp(-u * u);
  }
  return norm(p - (d.base + s * d.dir)) - kFingerRadius * (1 - kJointDepth * dip);
}

}  // namespace

double capsule_hand_sdf(Vec3 p) {
  double d = palm_sdf(p);
  for (const Digit& digit : hand_digits()) d = smooth_min(d, digit_sdf(digit, p), 0.3 * kFingerRadius);
  return d;
}

Mesh make_capsule_hand(double cell) {
  require(std::isfinite(cell) && cell > 0 && cell <= 0.1, "capsule hand needs 0 < cell <= 0.1");
  // The box: the palm and every digit's capsule, plus two cells so the grid's faces stay outside.
  Vec3 lo{-kPalmHalfX - kPalmRound, -kPalmHalfY - kPalmRound, -kPalmRound};
  Vec3 hi = -lo;
  for (const Digit& d : hand_digits())
    for (const Vec3 end : {d.base, d.base + (d.length[0] + d.length[1] + d.length[2]) * d.dir})
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], end[a] - kFingerRadius);
        hi[a] = std::max(hi[a], end[a] + kFingerRadius);
      }
  const Vec3 margin{2 * cell, 2 * cell, 2 * cell};
  return make_implicit_surface(capsule_hand_sdf, lo - margin, hi + margin, cell);
}

std::vector<Vec3> capsule_hand_necks() {
  std::vector<Vec3> necks;
  for (const Digit& d : hand_digits()) {
    necks.push_back(d.base + d.length[0] * d.dir);
    necks.push_back(d.base + (d.length[0] + d.length[1]) * d.dir);
  }
  return necks;
}

std::vector<Vec3> capsule_hand_finger_bases() {
  std::vector<Vec3> bases;
  for (const Digit& d : hand_digits()) {
    // Each axis starts inside the palm (or on its rectangle) and moves away from the rectangle, so
    // the palm's distance grows along it: bisect for its zero.
    double in = 0, out = d.length[0];
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (in + out);
      (palm_sdf(d.base + mid * d.dir) < 0 ? in : out) = mid;
    }
    bases.push_back(d.base + 0.5 * (in + out) * d.dir);
  }
  return bases;
}

namespace {

// The four-legged animal (four_legged_sdf's comment has the dimensions).
struct Limb {
  Vec3 start, dir;  // the axis, from inside the body
  double length, radius;
  double knee = -1;  // along the axis, or none
};

constexpr Vec3 kBodyRadii{1.0, 0.42, 0.38};
constexpr double kLegRadius = 0.12, kLegLength = 1.2, kKnee = 0.72;
constexpr double kNeckRadius = 0.13, kNeckLength = 0.72, kTailRadius = 0.05;
constexpr Vec3 kHeadRadii{0.28, 0.17, 0.18}, kHeadOffset{0.1, 0, 0.03};

const std::vector<Limb>& four_legged_limbs() {
  static const std::vector<Limb> limbs = [] {
    std::vector<Limb> out;
    for (const double x : {0.62, -0.62})    // front, hind
      for (const double y : {0.22, -0.22})  // left, right
        out.push_back(
            {{x, y, 0}, normalized(Vec3{0, y > 0 ? 0.12 : -0.12, -1}), kLegLength, kLegRadius, kKnee});
    out.push_back({{0.72, 0, 0.08}, normalized(Vec3{1, 0, 1.2}), kNeckLength, kNeckRadius});
    const Vec3 tail_start{-0.85, 0, 0.08}, tail_end{-1.6, 0, 0.42};
    out.push_back({tail_start, normalized(tail_end - tail_start), norm(tail_end - tail_start), kTailRadius});
    return out;
  }();
  return limbs;
}
constexpr std::size_t kNeck = 4, kTail = 5;

Vec3 limb_end(const Limb& l) {
  return l.start + l.length * l.dir;
}
Vec3 head_centre() {
  return limb_end(four_legged_limbs()[kNeck]) + kHeadOffset;
}

// Quilez's ellipsoid bound (exact on the surface); the centre, where it is 0/0, is inside.
double ellipsoid_sdf(Vec3 p, Vec3 centre, Vec3 r) {
  const Vec3 q = p - centre;
  const double k0 = norm(Vec3{q.x / r.x, q.y / r.y, q.z / r.z});
  const double k1 = norm(Vec3{q.x / (r.x * r.x), q.y / (r.y * r.y), q.z / (r.z * r.z)});
  if (k1 < 1e-12) return -std::min({r.x, r.y, r.z});
  return k0 * (k0 - 1) / k1;
}

double limb_sdf(const Limb& l, Vec3 p) {
  const double s = std::clamp(dot(p - l.start, l.dir), 0.0, l.length);
  double r = l.radius;
  if (l.knee >= 0) {
    const double u = (s - l.knee) / kJointWidth;
    r *= 1 - kJointDepth * std::exp(-u * u);
  }
  return norm(p - (l.start + s * l.dir)) - r;
}

// The two parameters t where start + t dir crosses the ellipsoid (t0 <= t1); start inside gives
// t0 < 0 < t1.
std::pair<double, double> ellipsoid_crossings(Vec3 start, Vec3 dir, Vec3 centre, Vec3 r) {
  const Vec3 q = start - centre;
  const Vec3 a{q.x / r.x, q.y / r.y, q.z / r.z}, b{dir.x / r.x, dir.y / r.y, dir.z / r.z};
  const double qa = dot(b, b), qb = 2 * dot(a, b), qc = dot(a, a) - 1;
  const double root = std::sqrt(qb * qb - 4 * qa * qc);
  return {(-qb - root) / (2 * qa), (-qb + root) / (2 * qa)};
}

}  // namespace

double four_legged_sdf(Vec3 p) {
  double d = ellipsoid_sdf(p, {0, 0, 0}, kBodyRadii);
  const std::vector<Limb>& limbs = four_legged_limbs();
  // The head on the neck first, then every limb on the body.
  const double head =
      smooth_min(ellipsoid_sdf(p, head_centre(), kHeadRadii), limb_sdf(limbs[kNeck], p), 0.3 * kNeckRadius);
  for (std::size_t i = 0; i < limbs.size(); ++i)
    d = smooth_min(d, i == kNeck ? head : limb_sdf(limbs[i], p), 0.3 * limbs[i].radius);
  return d;
}

Mesh make_four_legged(double cell) {
  require(std::isfinite(cell) && cell > 0 && cell <= 0.1, "four-legged shape needs 0 < cell <= 0.1");
  Vec3 lo = -kBodyRadii, hi = kBodyRadii;
  const auto grow = [&](Vec3 p, Vec3 r) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a] - r[a]);
      hi[a] = std::max(hi[a], p[a] + r[a]);
    }
  };
  for (const Limb& l : four_legged_limbs())
    for (const Vec3 end : {l.start, limb_end(l)}) grow(end, {l.radius, l.radius, l.radius});
  grow(head_centre(), kHeadRadii);
  const Vec3 margin{2 * cell, 2 * cell, 2 * cell};
  return make_implicit_surface(four_legged_sdf, lo - margin, hi + margin, cell);
}

FourLeggedTruth four_legged_truth() {
  FourLeggedTruth t;
  const std::vector<Limb>& limbs = four_legged_limbs();
  const auto exit_body = [](const Limb& l) {
    return l.start + ellipsoid_crossings(l.start, l.dir, {0, 0, 0}, kBodyRadii).second * l.dir;
  };
  for (std::size_t i = 0; i < 4; ++i) {
    t.leg_bases.push_back(exit_body(limbs[i]));
    t.knees.push_back(limbs[i].start + limbs[i].knee * limbs[i].dir);
    t.feet.push_back(limb_end(limbs[i]));
  }
  const Limb& neck = limbs[kNeck];
  t.neck_base = exit_body(neck);
  t.head_base =
      neck.start + ellipsoid_crossings(neck.start, neck.dir, head_centre(), kHeadRadii).first * neck.dir;
  t.tail_base = exit_body(limbs[kTail]);
  t.head_tip = head_centre() + Vec3{kHeadRadii.x, 0, 0};
  t.tail_tip = limb_end(limbs[kTail]);
  t.leg_radius = kLegRadius;
  t.knee_radius = kLegRadius * (1 - kJointDepth);
  t.neck_radius = kNeckRadius;
  t.tail_radius = kTailRadius;
  return t;
}

namespace {

// Exact signed distances of the primitives (Quilez's formulas).
double box_sdf(Vec3 p, Vec3 centre, Vec3 half, double round) {
  const Vec3 q{std::abs(p.x - centre.x) - half.x + round, std::abs(p.y - centre.y) - half.y + round,
               std::abs(p.z - centre.z) - half.z + round};
  const Vec3 out{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
  return norm(out) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0) - round;
}

// A vertical cylinder of radius r over z in [z0, z1].
double cylinder_sdf(Vec3 p, double cx, double cy, double r, double z0, double z1) {
  const double dr = std::hypot(p.x - cx, p.y - cy) - r;
  const double dz = std::max(z0 - p.z, p.z - z1);
  return std::min(std::max(dr, dz), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
}

double capsule_sdf(Vec3 p, Vec3 a, Vec3 b, double r) {
  const Vec3 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return norm(p - (a + t * ab)) - r;
}

}  // namespace

PartShape chair_shape() {
  PartShape s;
  s.parts.push_back([](Vec3 p) { return box_sdf(p, {0, 0, 0.5}, {0.25, 0.25, 0.035}, 0.01); });
  s.names.push_back("seat");
  s.parts.push_back([](Vec3 p) { return box_sdf(p, {0, 0.225, 0.775}, {0.25, 0.025, 0.24}, 0.01); });
  s.names.push_back("back");
  for (const double x : {-0.2, 0.2})
    for (const double y : {-0.2, 0.2}) {
      s.parts.push_back([x, y](Vec3 p) { return cylinder_sdf(p, x, y, 0.035, 0, 0.5); });
      s.names.push_back("leg");
    }
  s.lo = {-0.3, -0.3, -0.05};
  s.hi = {0.3, 0.3, 1.05};
  return s;
}

PartShape bracket_shape() {
  PartShape s;
  s.parts.push_back([](Vec3 p) { return box_sdf(p, {0, 0, 0.15}, {0.5, 0.35, 0.15}, 0.01); });
  s.names.push_back("base");
  s.parts.push_back([](Vec3 p) { return box_sdf(p, {-0.2, 0, 0.45}, {0.2, 0.25, 0.16}, 0.01); });
  s.names.push_back("block");
  s.parts.push_back([](Vec3 p) { return cylinder_sdf(p, 0.27, 0, 0.13, 0.25, 0.55); });
  s.names.push_back("boss");
  s.lo = {-0.55, -0.4, -0.05};
  s.hi = {0.55, 0.4, 0.65};
  return s;
}

PartShape cup_shape() {
  PartShape s;
  s.parts.push_back([](Vec3 p) {
    return std::max(cylinder_sdf(p, 0, 0, 0.4, 0, 0.8), -cylinder_sdf(p, 0, 0, 0.35, 0.05, 1.0));
  });
  s.names.push_back("body");
  s.parts.push_back([](Vec3 p) {
    // A torus in the xz plane around (0.4, 0, 0.4), radii 0.25 and 0.05, outside the body only.
    const double ring = std::hypot(p.x - 0.4, p.z - 0.4) - 0.25;
    return std::max(std::hypot(ring, p.y) - 0.05, 0.38 - p.x);
  });
  s.names.push_back("handle");
  s.lo = {-0.45, -0.45, -0.05};
  s.hi = {0.75, 0.45, 0.85};
  return s;
}

PartShape octopus_shape() {
  PartShape s;
  s.parts.push_back([](Vec3 p) {
    // An ellipsoid (radii 0.35, 0.35, 0.4) around (0, 0, 0.35); not exact, but its zero set is.
    const Vec3 q{p.x / 0.35, p.y / 0.35, (p.z - 0.35) / 0.4};
    return (norm(q) - 1) * 0.35;
  });
  s.names.push_back("head");
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * std::numbers::pi * k / 8;
    const Vec3 from{0.2 * std::cos(a), 0.2 * std::sin(a), 0.15},
        to{0.95 * std::cos(a), 0.95 * std::sin(a), -0.2};
    s.parts.push_back([from, to](Vec3 p) { return capsule_sdf(p, from, to, 0.06); });
    s.names.push_back("tentacle");
  }
  s.lo = {-1.05, -1.05, -0.3};
  s.hi = {1.05, 1.05, 0.8};
  return s;
}

Mesh make_part_shape(const PartShape& shape, double cell) {
  require(std::isfinite(cell) && cell > 0 && cell <= 0.1, "part shape needs 0 < cell <= 0.1");
  const auto sdf = [&](Vec3 p) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& part : shape.parts) d = std::min(d, part(p));
    return d;
  };
  return make_implicit_surface(sdf, shape.lo, shape.hi, cell);
}

std::vector<std::int32_t> part_labels(const PartShape& shape, const Mesh& mesh) {
  std::vector<std::int32_t> labels(mesh.face_count(), 0);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 c = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < shape.parts.size(); ++i)
      if (const double d = shape.parts[i](c); d < best) best = d, labels[f] = static_cast<std::int32_t>(i);
  }
  return labels;
}

}  // namespace reebshape
