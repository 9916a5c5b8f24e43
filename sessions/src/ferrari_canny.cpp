#include "graspscope/sessions/ferrari_canny.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "graspscope/core/error.hpp"
#include "graspscope/render/mass_properties.hpp"
#include "graspscope/render/mesh_orientation.hpp"

namespace graspscope::sessions {
namespace {

constexpr double kFarBeyond = 1e3;  // metres: further than any object

// Dex-Net's torque scale: 1 / median of the bounding box's max corner about the centre of mass.
double torque_scale_of(const render::TriangleMesh& mesh, const Eigen::Vector3d& com) {
  Eigen::Vector3d corner = render::bounding_box(mesh).max() - com;
  std::sort(corner.data(), corner.data() + 3);
  if (corner[1] > 0) return 1.0 / corner[1];
  return 1.0 / std::max(corner[2], 1e-6);  // a flat mesh: its largest extent
}

// A unit tangent basis of the plane normal to n: t1 = n x e_k normalised, e_k the axis along
// which n has its smallest component (the first on ties), t2 = n x t1.
std::array<Eigen::Vector3d, 2> tangent_basis(const Eigen::Vector3d& n) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(n[i]) < std::abs(n[k])) k = i;
  const Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::Unit(k)).normalized();
  return {t1, n.cross(t1)};
}

}  // namespace

void FerrariCannyParams::validate(const std::string& source) const {
  auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
  if (!std::isfinite(friction) || friction < 0) fail("friction must be a number >= 0");
  if (cone_facets < 3 || cone_facets > (kMaxHullWrenches - 4) / 2)
    fail("cone facets must be between 3 and " + std::to_string((kMaxHullWrenches - 4) / 2));
  if (!std::isfinite(finger_radius) || finger_radius <= 0)
    fail("finger radius must be positive metres");
  if (!std::isfinite(torque_scale) || torque_scale < 0)
    fail("torque scale must be >= 0 (0: the object's default)");
}

const char* contact_failure_name(ContactFailure failure) {
  switch (failure) {
    case ContactFailure::kNone:
      return "none";
    case ContactFailure::kMissed:
      return "missed";
    case ContactFailure::kJawInside:
      return "jaw_inside";
  }
  return "none";
}

struct GraspableObject::Oriented {
  render::TriangleMesh mesh;
  std::vector<std::string> warnings;
  explicit Oriented(const render::TriangleMesh& input) : mesh(input) {
    warnings = render::orientation_warnings(render::orient_outward(mesh));
  }
};

GraspableObject::GraspableObject(const render::TriangleMesh& mesh)
    : GraspableObject(Oriented(mesh)) {}

GraspableObject::GraspableObject(const Oriented& oriented) : caster_(oriented.mesh) {
  const render::MassProperties mass = render::mass_properties(oriented.mesh);
  center_of_mass_ = mass.center_of_mass;
  warnings_ = oriented.warnings;
  warnings_.insert(warnings_.end(), mass.warnings.begin(), mass.warnings.end());
  default_torque_scale_ = torque_scale_of(oriented.mesh, center_of_mass_);
}

JawContacts GraspableObject::close_jaws(const JawGrasp& grasp) const {
  JawContacts result;
  std::array<Contact, 2> contacts;
  for (int jaw = 0; jaw < 2; ++jaw) {
    const double sign = jaw == 0 ? -1.0 : 1.0;
    const Eigen::Vector3d start = grasp.center + sign * grasp.width / 2 * grasp.axis;
    const Eigen::Vector3d direction = -sign * grasp.axis;
    // Cast past the opening, so that a jaw inside the object meets the surface from behind.
    const auto hit = caster_.cast(start, direction, kFarBeyond);
    if (hit && hit->outward_normal.dot(direction) > 0) {
      result.failure = ContactFailure::kJawInside;
      return result;
    }
    if (!hit || hit->distance > grasp.width) {
      result.failure = ContactFailure::kMissed;
      return result;
    }
    contacts[jaw] = {hit->point, -hit->outward_normal, direction};
  }
  result.contacts = contacts;
  return result;
}

void grasp_wrenches(const std::array<Contact, 2>& contacts, const Eigen::Vector3d& center_of_mass,
                    double torque_scale, const FerrariCannyParams& params,
                    std::vector<Wrench>& out) {
  out.clear();
  const int facets = params.cone_facets;
  const double mu = params.friction;
  for (const Contact& c : contacts) {
    const double magnitude = std::max(c.approach.dot(c.normal), 0.0);
    const auto [t1, t2] = tangent_basis(c.normal);
    const Eigen::Vector3d arm = torque_scale * (c.point - center_of_mass);
    for (int j = 0; j < facets; ++j) {
      const double a = 2.0 * M_PI * j / facets;
      const Eigen::Vector3d f = magnitude * (c.normal + mu * (std::cos(a) * t1 + std::sin(a) * t2));
      Wrench w;
      w << f, arm.cross(f);
      out.push_back(w);
    }
    if (params.soft_fingers) {
      const Eigen::Vector3d torsion = magnitude * torque_scale * M_PI * params.finger_radius *
                                      params.finger_radius * mu * c.normal;
      for (double sign : {1.0, -1.0}) {
        Wrench w;
        w << Eigen::Vector3d::Zero(), sign * torsion;
        out.push_back(w);
      }
    }
  }
}

bool force_closure(const std::array<Contact, 2>& contacts, double friction) {
  const Eigen::Vector3d line = contacts[1].point - contacts[0].point;
  const double length = line.norm();
  if (length <= 0) return false;
  const double cos_cone = std::cos(std::atan(friction));
  return contacts[0].normal.dot(line) / length >= cos_cone &&
         contacts[1].normal.dot(-line) / length >= cos_cone;
}

EpsilonResult ferrari_canny(const GraspableObject& object, const JawGrasp& grasp,
                            const FerrariCannyParams& params) {
  EpsilonResult result;
  result.contacts = object.close_jaws(grasp);
  if (!result.contacts.contacts) return result;
  const auto& contacts = *result.contacts.contacts;
  result.force_closure = force_closure(contacts, params.friction);
  thread_local std::vector<Wrench> wrenches;
  const double scale =
      params.torque_scale > 0 ? params.torque_scale : object.default_torque_scale();
  grasp_wrenches(contacts, object.center_of_mass(), scale, params, wrenches);
  result.epsilon = origin_ball_in_hull(wrenches).radius;
  return result;
}

}  // namespace graspscope::sessions
