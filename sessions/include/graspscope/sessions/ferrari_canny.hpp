// The Ferrari-Canny epsilon of a parallel-jaw grasp on a mesh (Dex-Net's metric; thesis 2.2).
// The jaws close along the grasp axis until they touch the surface (ray casts); each contact
// gives a discretised friction cone of forces and their torques about the centre of mass, and
// with soft fingers a pair of torsions about the contact normal. Epsilon is the radius of the
// largest origin-centred ball inside the convex hull of those wrenches (wrench_hull.hpp).
// Conventions (tangent basis, torque scale) are spelled out in docs/formats.md.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/render/mesh_ray_caster.hpp"
#include "graspscope/render/triangle_mesh.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/wrench_hull.hpp"

namespace graspscope::sessions {

struct GRASPSCOPE_SESSIONS_API FerrariCannyParams {
  double friction = 0.5;         // Coulomb coefficient mu
  int cone_facets = 8;           // edges of each discretised friction cone
  bool soft_fingers = true;      // torsion about each contact normal
  double finger_radius = 0.005;  // metres: the soft contact patch radius r
  // Scales torques against forces; 0: the object's default, 1 / median of the bounding box's max
  // corner about the centre of mass (dex-net's choice).
  double torque_scale = 0.0;
  // Error naming source and the parameter for values out of range (friction >= 0, 3 to 30 cone
  // facets, positive finger radius, non-negative torque scale).
  void validate(const std::string& source) const;
};

// A parallel-jaw grasp in an object's frame: the jaws start width / 2 either side of the centre
// along the unit axis and close towards each other.
struct JawGrasp {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double width = 0.05;
};

struct Contact {
  Eigen::Vector3d point;     // metres
  Eigen::Vector3d normal;    // inward unit surface normal
  Eigen::Vector3d approach;  // unit direction the jaw closes in
};

enum class ContactFailure {
  kNone,
  kMissed,     // a jaw closes on nothing within the opening
  kJawInside,  // a jaw starts inside the object (the opening is too narrow there)
};
// "none", "missed", "jaw_inside"
GRASPSCOPE_SESSIONS_API const char* contact_failure_name(ContactFailure failure);

struct JawContacts {
  std::optional<std::array<Contact, 2>> contacts;
  ContactFailure failure = ContactFailure::kNone;
};

// A mesh ready to be grasped: its ray caster, centre of mass and default torque scale.
class GRASPSCOPE_SESSIONS_API GraspableObject {
 public:
  // Error when the mesh has no triangles; an open mesh gets a thin-shell centre of mass and a
  // warning.
  // An inside-out or inconsistently wound mesh is oriented outward first (render::orient_outward),
  // with a warning, so that its jaws meet its surface from outside.
  explicit GraspableObject(const render::TriangleMesh& mesh);
  JawContacts close_jaws(const JawGrasp& grasp) const;
  const Eigen::Vector3d& center_of_mass() const { return center_of_mass_; }
  double default_torque_scale() const { return default_torque_scale_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  struct Oriented;  // the mesh turned outward, and what that changed
  explicit GraspableObject(const Oriented& oriented);

  render::MeshRayCaster caster_;
  Eigen::Vector3d center_of_mass_;
  double default_torque_scale_ = 1.0;
  std::vector<std::string> warnings_;
};

// The wrench columns of two contacts: F cone edges each, plus two torsions each with soft
// fingers. Appends to out (cleared first).
GRASPSCOPE_SESSIONS_API void grasp_wrenches(const std::array<Contact, 2>& contacts,
                                            const Eigen::Vector3d& center_of_mass,
                                            double torque_scale, const FerrariCannyParams& params,
                                            std::vector<Wrench>& out);

// The cheap two-contact test: the line between the contacts lies inside both friction cones.
GRASPSCOPE_SESSIONS_API bool force_closure(const std::array<Contact, 2>& contacts, double friction);

struct EpsilonResult {
  double epsilon = 0.0;
  bool force_closure = false;
  JawContacts contacts;
};

GRASPSCOPE_SESSIONS_API EpsilonResult ferrari_canny(const GraspableObject& object,
                                                    const JawGrasp& grasp,
                                                    const FerrariCannyParams& params);

}  // namespace graspscope::sessions
