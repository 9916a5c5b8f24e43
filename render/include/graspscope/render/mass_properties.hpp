// Mass properties of a mesh under uniform density: volume, centre of mass and inertia of the
// solid for closed meshes; a thin-shell estimate from the surface, with a warning, for open ones.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "graspscope/render/export.hpp"
#include "graspscope/render/triangle_mesh.hpp"

namespace graspscope::render {

struct MassProperties {
  bool closed = false;  // every edge shared by exactly two faces, wound consistently once oriented
  bool from_surface = false;  // true: the open-mesh fallback (thin shell) was used
  double volume = 0.0;        // m^3 (0 for open meshes)
  double area = 0.0;          // m^2
  double mass = 0.0;          // kg: density * volume, or density * area for a shell
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // metres, mesh frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2 about the centre of mass, mesh axes
  Eigen::AlignedBox3d bounding_box;
  std::vector<std::string> warnings;
};

struct EdgeReport {
  std::size_t boundary_edges = 0;     // used by one face
  std::size_t nonmanifold_edges = 0;  // used by three or more faces
  std::size_t misoriented_edges = 0;  // shared by two faces that wind it the same way
  bool closed() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0;
  }
};

GRASPSCOPE_RENDER_API EdgeReport edge_report(const TriangleMesh& mesh);

// density in kg/m^3 for closed meshes (kg/m^2 for the surface fallback). Computed on a copy
// oriented by orient_outward, whose repairs are the first warnings.
GRASPSCOPE_RENDER_API MassProperties mass_properties(const TriangleMesh& mesh,
                                                     double density = 1000.0);

}  // namespace graspscope::render
