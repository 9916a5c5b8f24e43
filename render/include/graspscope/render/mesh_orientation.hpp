// Outward, consistent winding for meshes from the wild: inside-out files (negative signed volume)
// and files whose faces disagree across shared edges are repaired on load, before anything casts
// rays at them (a jaw that meets a back face reads as starting inside) or integrates their volume.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "graspscope/render/export.hpp"
#include "graspscope/render/triangle_mesh.hpp"

namespace graspscope::render {

// What orient_outward found and changed. A part is a set of triangles connected through edges
// that exactly two triangles share (an edge shared by three or more joins no parts).
struct OrientationReport {
  std::size_t parts = 0;
  std::size_t inside_out_parts = 0;       // most of their area wound inward; turned outward
  std::size_t disagreeing_triangles = 0;  // wound against the rest of their part; flipped
  std::size_t flipped_triangles = 0;      // all reversed triangles, for either reason
  std::size_t undecided_parts = 0;        // open and (nearly) flat: the file's majority was kept
  std::size_t conflicting_edges = 0;      // no winding makes these agree (non-orientable part)
};

// Makes the winding agree across every edge two triangles share (propagated over each part from
// its first triangle), then turns each part outward: a closed part by the sign of its volume; an
// open part by the sign of its volume about its bounding-box centre when that volume is clearly
// not zero (at least 1% of area x bounding-box diagonal: a box without its lid has 9.6%, a
// hemispherical bowl 8.3%), otherwise the winding most of its area had in the file is kept.
// Vertices are untouched; only corner order changes.
GRASPSCOPE_RENDER_API OrientationReport orient_outward(TriangleMesh& mesh);

// One sentence per kind of change or doubt in the report; empty when the mesh was already
// consistent and outward.
GRASPSCOPE_RENDER_API std::vector<std::string> orientation_warnings(
    const OrientationReport& report);

}  // namespace graspscope::render
