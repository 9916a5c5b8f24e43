#include "convex_hull.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cstdio>

#include "graspscope/core/error.hpp"

namespace graspscope::render {

std::vector<Eigen::Vector3i> convex_hull_triangles(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) throw Error("convex hull needs at least four points");
  std::vector<coordT> coords;
  coords.reserve(points.size() * 3);
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});

  qhT qh_storage;
  qhT* qh = &qh_storage;
  QHULL_LIB_CHECK
  // Qhull reports degenerate input on its error stream; the toolkit reports it as one Error.
  FILE* quiet = std::fopen("/dev/null", "w");
  qh_zero(qh, quiet);
  char options[] = "qhull Qt";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                  options, nullptr, quiet);
  std::vector<Eigen::Vector3i> triangles;
  if (status == 0) {
    facetT* facet;
    FORALLfacets {
      Eigen::Vector3i t;
      int k = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) { t[k++] = qh_pointid(qh, vertex->point); }
      const Eigen::Vector3d a = points[t[0]], b = points[t[1]], c = points[t[2]];
      const Eigen::Vector3d normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      if ((b - a).cross(c - a).dot(normal) < 0) std::swap(t[1], t[2]);
      triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (quiet != nullptr) std::fclose(quiet);
  if (status != 0) throw Error("convex hull failed: the points are flat or degenerate");
  return triangles;
}

}  // namespace graspscope::render
