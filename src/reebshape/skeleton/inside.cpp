#include "reebshape/skeleton/inside.hpp"

#include "reebshape/mesh/analysis.hpp"

namespace reebshape {

InsideCount count_points_inside(const Mesh& mesh, const EnhancedSkeleton& sk) {
  InsideCount c;
  for (const SkeletonArc& arc : sk.arcs) {
    for (const Vec3& p : arc.polyline) {
      ++c.points;
      c.inside += winding_number(mesh, p) > 0.5;
    }
  }
  return c;
}

}  // namespace reebshape
