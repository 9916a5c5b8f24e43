// The Ferrari-Canny L1 quality of a set of wrenches: the radius of the largest ball about the
// origin inside their 6-D convex hull, i.e. the distance from the origin to the nearest hull
// facet; 0 when the origin is outside the hull or on its boundary, or the hull is flat.
//
// Exact, and much cheaper than the full hull: an inner polytope with wrenches for vertices grows
// only where the origin is closest to its boundary (the expanding-polytope idea of collision
// detection). Each round takes the facet nearest the origin and asks which wrench lies furthest
// along its outward normal; a wrench beyond the facet becomes a new vertex (beneath-beyond), and
// when none is, that facet is a facet of the true hull: its distance is the answer (if every
// facet has the origin behind it), or the origin lies outside the hull.
#pragma once

#include <Eigen/Core>
#include <span>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

using Wrench = Eigen::Matrix<double, 6, 1>;

inline constexpr int kMaxHullWrenches = 64;

struct WrenchHullResult {
  double radius = 0.0;            // the quality; 0 unless the origin is strictly inside
  bool full_dimensional = false;  // the wrenches span R^6
  bool contains_origin = false;   // strictly inside
  int vertices = 0;               // wrenches the inner polytope used
};

// At most kMaxHullWrenches wrenches (GS_CHECK).
GRASPSCOPE_SESSIONS_API WrenchHullResult origin_ball_in_hull(std::span<const Wrench> wrenches);

}  // namespace graspscope::sessions
