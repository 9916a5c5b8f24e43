#include "graspscope/sessions/analytic_scorer.hpp"

#include "graspscope/core/error.hpp"
#include "graspscope/sessions/grasp_collision.hpp"

namespace graspscope::sessions {

void AnalyticScorerOptions::validate(const std::string& source) const {
  metric.validate(source);
  uncertainty.validate(source);
  bins.validate(source + ": bins");
  gripper.validate(source);
}

AnalyticScorer::AnalyticScorer(const render::Scene& scene, const AnalyticScorerOptions& options)
    : scene_(scene), options_(options) {
  options_.validate("analytic scorer");
  if (scene.objects.empty()) throw Error("the analytic scorer needs a scene with objects");
  for (const render::SceneObject& o : scene.objects) {
    objects_.emplace_back(*o.mesh);
    Eigen::AlignedBox3d box;
    for (const auto& v : o.mesh->vertices) box.extend(o.pose * v);
    bounds_.push_back(box);
  }
}

AnalyticScorer::Placed AnalyticScorer::place(const Grasp2D& grasp, AnalyticScore& result) const {
  Placed placed;
  const render::RigidTransform in_camera = grasp.pose_in_camera(scene_.intrinsics);
  placed.in_world = scene_.camera_pose.isometry() * in_camera.isometry();
  placed.reach = in_camera.translation.z();
  const Eigen::Vector3d center = placed.in_world.translation();

  // The grasped object: the one whose bounds lie nearest the grasp centre.
  int chosen = 0;
  for (int i = 1; i < static_cast<int>(bounds_.size()); ++i)
    if (bounds_[i].exteriorDistance(center) < bounds_[chosen].exteriorDistance(center)) chosen = i;
  result.object = chosen;
  placed.to_object = scene_.objects[chosen].pose.inverse();
  const EpsilonResult nominal_eps = ferrari_canny(
      objects_[chosen], placed.object_grasp(placed.in_world, grasp.width), options_.metric);
  result.epsilon = nominal_eps.epsilon;
  result.force_closure = nominal_eps.force_closure;
  result.contact_failure = nominal_eps.contacts.failure;
  result.in_collision =
      check_collision(swept_jaws(placed.in_world, placed.reach, grasp.width, options_.gripper),
                      scene_, bounds_)
          .in_collision;
  return placed;
}

JawGrasp AnalyticScorer::Placed::object_grasp(const Eigen::Isometry3d& gripper_in_world,
                                              double width) const {
  JawGrasp g;
  g.center = to_object * gripper_in_world.translation();
  g.axis = to_object.linear() * gripper_in_world.linear().col(1);
  g.width = width;
  return g;
}

AnalyticScore AnalyticScorer::nominal(const Grasp2D& grasp) const {
  AnalyticScore result;
  place(grasp, result);
  result.robust_epsilon = result.epsilon;
  std::vector<double> counts(static_cast<std::size_t>(options_.bins.classes()), 0.0);
  counts[options_.bins.class_of(result.epsilon, result.in_collision)] = 1.0;
  result.quality = quality_from_distribution(std::move(counts), "analytic scorer");
  return result;
}

AnalyticScore AnalyticScorer::score(const Grasp2D& grasp, RandomStream& random) const {
  AnalyticScore result;
  const Placed placed = place(grasp, result);
  const Eigen::Isometry3d& in_world = placed.in_world;
  const double reach = placed.reach;
  const GraspableObject& object = objects_[result.object];
  const Eigen::Vector3d& com = object.center_of_mass();
  auto object_grasp = [&](const Eigen::Isometry3d& gripper) {
    return placed.object_grasp(gripper, grasp.width);
  };

  const std::vector<Perturbation> draws =
      sample_perturbations(options_.uncertainty, options_.metric.friction, random);
  std::vector<double> counts(static_cast<std::size_t>(options_.bins.classes()), 0.0);
  FerrariCannyParams sampled = options_.metric;
  for (const Perturbation& p : draws) {
    // The gripper moves in the world about the grasp centre; the object in its own frame.
    Eigen::Isometry3d gripper = in_world;
    gripper.linear() = p.gripper.linear() * in_world.linear();
    gripper.translation() += p.gripper.translation();
    Perturbation object_only = p;
    object_only.gripper = Eigen::Isometry3d::Identity();
    sampled.friction = p.friction;
    const double eps =
        ferrari_canny(object, perturbed_grasp(object_grasp(gripper), object_only, com), sampled)
            .epsilon;
    const bool collides =
        check_collision(swept_jaws(gripper, reach, grasp.width, options_.gripper), scene_, bounds_)
            .in_collision;
    result.sample_epsilons.push_back(eps);
    result.sample_collisions.push_back(collides);
    result.robust_epsilon += eps;
    counts[options_.bins.class_of(eps, collides)] += 1.0;
  }
  result.robust_epsilon /= static_cast<double>(draws.size());
  result.quality = quality_from_distribution(std::move(counts), "analytic scorer");
  return result;
}

}  // namespace graspscope::sessions
