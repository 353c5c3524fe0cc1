// The deformation skeleton's invariants (what EnhancedSkeleton promises of its joints and bones),
// checked by the tests that build skeletons: tests/skeleton and the dataset sweep.
#pragma once

#include <string>
#include <vector>

#include "reebshape/mesh/union_find.hpp"
#include "reebshape/skeleton/skeleton.hpp"

namespace reebshape::testing {

/// The first invariant `sk` breaks, or "". Joints = the nodes (joint i = node i, of kind node or
/// root, one root per graph component, the highest), then every constriction and junction once, at
/// its contour (non-empty), level and centroid on its arc, arc by arc in increasing f. Bones = arcs
/// + constrictions + junctions: each arc's bones chain from its lower node through its
/// articulations to its upper node, each polyline ending at its articulation joints.
inline std::string skeleton_joint_error(const EnhancedSkeleton& sk) {
  const std::size_t nodes = sk.nodes.size();
  if (sk.joints.size() != nodes + sk.constrictions.size() + sk.junctions.size())
    return "joints != nodes + constrictions + junctions";
  if (sk.bones.size() != sk.arcs.size() + sk.constrictions.size() + sk.junctions.size())
    return "bones != arcs + constrictions + junctions";
  detail::UnionFind components(nodes);
  for (const SkeletonArc& arc : sk.arcs) components.unite(arc.from, arc.to);
  std::vector<std::uint32_t> root(nodes, kInvalid);
  for (std::uint32_t n = 0; n < nodes; ++n) {
    const Joint& j = sk.joints[n];
    if (j.node != n || (j.kind != JointKind::node && j.kind != JointKind::root) || j.f != sk.nodes[n].value ||
        j.arc != kInvalid || !j.contour.empty())
      return "joint " + std::to_string(n) + " is not node " + std::to_string(n);
    if (j.kind != JointKind::root) continue;
    std::uint32_t& r = root[components.find(n)];
    if (r != kInvalid)
      return "two roots in one component: nodes " + std::to_string(r) + " and " + std::to_string(n);
    r = n;
  }
  for (std::uint32_t n = 0; n < nodes; ++n) {
    const std::uint32_t r = root[components.find(n)];
    if (r == kInvalid) return "no root in the component of node " + std::to_string(n);
    if (sk.nodes[n].value > sk.nodes[r].value) return "node " + std::to_string(n) + " is above its root";
  }
  std::vector<int> seen_constriction(sk.constrictions.size()), seen_junction(sk.junctions.size());
  for (std::size_t i = nodes; i < sk.joints.size(); ++i) {
    const Joint& j = sk.joints[i];
    const std::string name = "joint " + std::to_string(i);
    const bool constriction = j.kind == JointKind::constriction;
    if (!constriction && j.kind != JointKind::junction) return name + " (past the nodes) is a node";
    if (j.node != kInvalid || (constriction ? j.junction != kInvalid : j.constriction != kInvalid))
      return name + " has a second reference";
    const std::uint32_t index = constriction ? j.constriction : j.junction;
    if (index >= (constriction ? sk.constrictions.size() : sk.junctions.size()))
      return name + ": no such cut";
    ++(constriction ? seen_constriction : seen_junction)[index];
    struct Cut {
      std::uint32_t arc;
      double f;
      Vec3 centroid;
      const std::vector<Vec3>* contour;
    };
    const Cut cut = constriction ? Cut{sk.constrictions[index].arc, sk.constrictions[index].f,
                                       sk.constrictions[index].centroid, &sk.constrictions[index].contour}
                                 : Cut{sk.junctions[index].arc, sk.junctions[index].f,
                                       sk.junctions[index].centroid, &sk.junctions[index].contour};
    if (j.arc != cut.arc || j.f != cut.f || j.position != cut.centroid || j.contour != *cut.contour)
      return name + " is not at its cut's contour";
    if (j.contour.empty()) return name + ": an empty contour";
    const Joint& before = sk.joints[i - 1];
    if (i > nodes && (before.arc > j.arc || (before.arc == j.arc && before.f > j.f)))
      return name + ": articulations not arc by arc in increasing f";
  }
  for (const std::vector<int>* seen : {&seen_constriction, &seen_junction})
    for (const int count : *seen)
      if (count != 1) return "a constriction or junction without exactly one joint";
  std::size_t b = 0;
  for (std::uint32_t a = 0; a < sk.arcs.size(); ++a) {
    std::uint32_t at = sk.arcs[a].from;
    for (; b < sk.bones.size() && sk.bones[b].arc == a; ++b) {
      const Bone& bone = sk.bones[b];
      const std::string name = "bone " + std::to_string(b);
      if (bone.from != at || bone.to >= sk.joints.size()) return name + " does not go on from the last joint";
      if (bone.to != sk.arcs[a].to) {
        const Joint& j = sk.joints[bone.to];
        if (j.arc != a) return name + " ends at a joint of another arc";
        if (bone.polyline.empty() || bone.polyline.back() != j.position) return name + " ends off its joint";
      }
      if (bone.from >= nodes &&
          (bone.polyline.empty() || bone.polyline.front() != sk.joints[bone.from].position))
        return name + " starts off its joint";
      at = bone.to;
    }
    if (at != sk.arcs[a].to) return "the bones of arc " + std::to_string(a) + " do not reach its upper node";
  }
  if (b != sk.bones.size()) return "bones not arc by arc";
  return "";
}

}  // namespace reebshape::testing
