// The toolkit's default scorer, needing no network: each image grasp becomes a 3-D parallel-jaw
// grasp on the scene object it is nearest, and its quality distribution over the classes is the
// share of its Monte-Carlo perturbations in each metric bin (thesis 5.2): a perturbed gripper in
// collision with the scene (meshes and table), or one without force closure, counts in class 0.
// The metric is the grasped object's own, as in Dex-Net; collisions are checked against the
// scene as it stands.
#pragma once

#include <string>
#include <vector>

#include "graspscope/core/random_stream.hpp"
#include "graspscope/render/scene.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/ferrari_canny.hpp"
#include "graspscope/sessions/grasp2d.hpp"
#include "graspscope/sessions/grasp_quality.hpp"
#include "graspscope/sessions/gripper.hpp"
#include "graspscope/sessions/robust_epsilon.hpp"

namespace graspscope::sessions {

struct GRASPSCOPE_SESSIONS_API AnalyticScorerOptions {
  FerrariCannyParams metric;
  PoseUncertainty uncertainty;
  MetricBins bins = default_epsilon_bins();
  Gripper gripper;
  void validate(const std::string& source) const;
};

struct AnalyticScore {
  Quality quality;
  double epsilon = 0.0;         // the nominal grasp's
  double robust_epsilon = 0.0;  // the mean over the perturbations
  bool force_closure = false;
  bool in_collision = false;  // the nominal grasp
  int object = -1;            // index into the scene's objects, -1 when it has none
  ContactFailure contact_failure = ContactFailure::kNone;
  std::vector<double> sample_epsilons;
  std::vector<bool> sample_collisions;
};

class GRASPSCOPE_SESSIONS_API AnalyticScorer {
 public:
  // Error when the scene has no objects or the options are out of range.
  AnalyticScorer(const render::Scene& scene, const AnalyticScorerOptions& options);
  AnalyticScore score(const Grasp2D& grasp, RandomStream& random) const;
  // The nominal grasp alone, no perturbations: its quality is one-hot at its own class (the raw
  // grasp function of thesis Figure 3.5).
  AnalyticScore nominal(const Grasp2D& grasp) const;
  const AnalyticScorerOptions& options() const { return options_; }

 private:
  // The grasp in the world and against the object it is nearest, with the nominal epsilon and
  // collision filled into result.
  struct Placed {
    Eigen::Isometry3d in_world;
    Eigen::Isometry3d to_object;  // world -> the grasped object's mesh frame
    double reach = 0.0;           // camera to grasp centre along the approach, metres
    JawGrasp object_grasp(const Eigen::Isometry3d& gripper_in_world, double width) const;
  };
  Placed place(const Grasp2D& grasp, AnalyticScore& result) const;

  const render::Scene& scene_;
  AnalyticScorerOptions options_;
  std::vector<GraspableObject> objects_;
  std::vector<Eigen::AlignedBox3d> bounds_;  // world frame
};

}  // namespace graspscope::sessions
