// The robust Ferrari-Canny epsilon (Seita et al., Dex-Net; thesis 2.2, Figure 2.7): the mean of
// epsilon over Monte-Carlo perturbations of the gripper pose, the object pose and the friction
// coefficient. Defaults are dex-net's api_defaults (docs/formats.md): rotations are rotation
// vectors with Gaussian components; the gripper turns about the grasp centre, the object about
// its centre of mass; friction is a Gaussian truncated at 0.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "graspscope/core/random_stream.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/ferrari_canny.hpp"

namespace graspscope::sessions {

struct GRASPSCOPE_SESSIONS_API PoseUncertainty {
  int samples = 25;
  double grasp_translation_sigma = 0.001;   // metres
  double grasp_rotation_sigma = 0.001;      // radians
  double object_translation_sigma = 0.005;  // metres
  double object_rotation_sigma = 0.01;      // radians
  double friction_sigma = 0.316;            // dex-net's friction variance 0.1, as a deviation
  void validate(const std::string& source) const;  // Error naming source and the field
};

// One draw: rigid perturbations of the gripper (about the grasp centre) and of the object
// (about its centre of mass), and a friction coefficient.
struct Perturbation {
  Eigen::Isometry3d gripper = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d object = Eigen::Isometry3d::Identity();
  double friction = 0.5;
};

GRASPSCOPE_SESSIONS_API std::vector<Perturbation> sample_perturbations(
    const PoseUncertainty& uncertainty, double friction, RandomStream& random);

// The grasp after a perturbation, in the (perturbed) object's own frame.
GRASPSCOPE_SESSIONS_API JawGrasp perturbed_grasp(const JawGrasp& grasp,
                                                 const Perturbation& perturbation,
                                                 const Eigen::Vector3d& center_of_mass);

struct RobustEpsilon {
  double mean = 0.0;            // the robust epsilon
  std::vector<double> samples;  // epsilon of each perturbation (0 for a failed contact)
};

GRASPSCOPE_SESSIONS_API RobustEpsilon robust_ferrari_canny(
    const GraspableObject& object, const JawGrasp& grasp, const FerrariCannyParams& params,
    const std::vector<Perturbation>& perturbations);

}  // namespace graspscope::sessions
