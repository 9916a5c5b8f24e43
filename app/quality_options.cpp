#include "quality_options.hpp"

namespace graspscope::app {

void add_metric_options(CLI::App& cmd, sessions::FerrariCannyParams& p) {
  cmd.add_option("--friction", p.friction, "Coulomb friction coefficient mu")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--cone-facets", p.cone_facets, "Edges of each discretised friction cone")
      ->capture_default_str()
      ->check(CLI::Range(3, (sessions::kMaxHullWrenches - 4) / 2));
  cmd.add_flag("--soft-fingers,!--no-soft-fingers", p.soft_fingers,
               "Soft contacts resist torsion about their normal (default on)");
  cmd.add_option("--finger-radius", p.finger_radius, "Soft contact patch radius, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--torque-scale", p.torque_scale,
                 "Scale of torques against forces (default: 1 / median of the bounding box's "
                 "max corner about the centre of mass, per metre)")
      ->check(CLI::PositiveNumber);
}

void add_uncertainty_options(CLI::App& cmd, sessions::PoseUncertainty& u,
                             const std::string& samples_flag, const std::string& samples_help) {
  cmd.add_option(samples_flag, u.samples, samples_help)->check(CLI::Range(1, 100000));
  cmd.add_option("--grasp-sigma-t", u.grasp_translation_sigma,
                 "Gripper translation noise (per axis), metres")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--grasp-sigma-r", u.grasp_rotation_sigma,
                 "Gripper rotation noise (rotation vector, per axis), radians")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--object-sigma-t", u.object_translation_sigma,
                 "Object translation noise (per axis), metres")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--object-sigma-r", u.object_rotation_sigma,
                 "Object rotation noise about its centre of mass, radians")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--friction-sigma", u.friction_sigma,
                 "Friction noise (Gaussian truncated at 0), standard deviation")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

}  // namespace graspscope::app
