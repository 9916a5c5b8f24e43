#include "graspscope/sessions/robust_epsilon.hpp"

#include <cmath>

#include "graspscope/core/error.hpp"
#include "graspscope/core/parallel.hpp"

namespace graspscope::sessions {
namespace {

Eigen::Vector3d gaussian_vector(double sigma, RandomStream& random) {
  return {random.normal(0.0, sigma), random.normal(0.0, sigma), random.normal(0.0, sigma)};
}

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Eigen::Isometry3d random_motion(double translation_sigma, double rotation_sigma,
                                RandomStream& random) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation_from_vector(gaussian_vector(rotation_sigma, random));
  t.translation() = gaussian_vector(translation_sigma, random);
  return t;
}

}  // namespace

void PoseUncertainty::validate(const std::string& source) const {
  if (samples < 1) throw Error(source + ": samples must be at least 1");
  const std::pair<const char*, double> sigmas[] = {
      {"grasp translation sigma", grasp_translation_sigma},
      {"grasp rotation sigma", grasp_rotation_sigma},
      {"object translation sigma", object_translation_sigma},
      {"object rotation sigma", object_rotation_sigma},
      {"friction sigma", friction_sigma}};
  for (const auto& [name, value] : sigmas)
    if (!std::isfinite(value) || value < 0)
      throw Error(source + ": " + name + " must be a number >= 0");
}

std::vector<Perturbation> sample_perturbations(const PoseUncertainty& u, double friction,
                                               RandomStream& random) {
  std::vector<Perturbation> draws(static_cast<std::size_t>(u.samples));
  for (Perturbation& p : draws) {
    p.gripper = random_motion(u.grasp_translation_sigma, u.grasp_rotation_sigma, random);
    p.object = random_motion(u.object_translation_sigma, u.object_rotation_sigma, random);
    p.friction = friction;
    if (u.friction_sigma > 0) {
      do {
        p.friction = random.normal(friction, u.friction_sigma);
      } while (p.friction < 0);
    }
  }
  return draws;
}

JawGrasp perturbed_grasp(const JawGrasp& grasp, const Perturbation& p, const Eigen::Vector3d& com) {
  // The gripper moves about the grasp centre ...
  const Eigen::Vector3d center = grasp.center + p.gripper.translation();
  const Eigen::Vector3d axis = p.gripper.linear() * grasp.axis;
  // ... and the object about its centre of mass: x -> R (x - com) + com + t. The grasp in the
  // moved object's frame is the inverse motion applied to the moved gripper.
  const Eigen::Matrix3d r_inverse = p.object.linear().transpose();
  JawGrasp out = grasp;
  out.center = r_inverse * (center - com - p.object.translation()) + com;
  out.axis = (r_inverse * axis).normalized();
  return out;
}

RobustEpsilon robust_ferrari_canny(const GraspableObject& object, const JawGrasp& grasp,
                                   const FerrariCannyParams& params,
                                   const std::vector<Perturbation>& perturbations) {
  GS_CHECK(!perturbations.empty(), "a robust epsilon needs at least one perturbation");
  RobustEpsilon result;
  // On all cores, each perturbation's epsilon into its own slot and the mean summed in order:
  // the same numbers for any number of threads.
  result.samples.assign(perturbations.size(), 0.0);
  parallel_for(perturbations.size(), [&](std::size_t i) {
    FerrariCannyParams sampled = params;
    sampled.friction = perturbations[i].friction;
    result.samples[i] =
        ferrari_canny(object, perturbed_grasp(grasp, perturbations[i], object.center_of_mass()),
                      sampled)
            .epsilon;
  });
  for (double eps : result.samples) result.mean += eps;
  result.mean /= static_cast<double>(perturbations.size());
  return result;
}

}  // namespace graspscope::sessions
