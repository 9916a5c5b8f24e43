#include "graspscope/sessions/score_run.hpp"

#include "graspscope/render/depth_image_file.hpp"
#include "graspscope/sessions/scene_spec.hpp"

namespace graspscope::sessions {
namespace fs = std::filesystem;
namespace {

bool is_scene_file(const fs::path& path) {
  const std::string ext = path.extension().string();
  return ext == ".yaml" || ext == ".yml";
}

// The scene the grasps were sampled on, seen by the grasp file's camera.
BuiltScene scene_for(const fs::path& scene, const GraspFile& grasps) {
  SceneSpec spec;
  if (is_scene_file(scene)) {
    spec = read_scene_file(scene);
  } else {
    ObjectSpec object;
    object.mesh = scene;
    spec.objects = {object};
  }
  spec.camera.intrinsics = grasps.intrinsics;
  spec.camera.pose = grasps.camera_pose;
  return build_scene(spec);
}

}  // namespace

ScoreRun run_score(const fs::path& grasps_file, const ScoreSpec& spec) {
  ScoreRun run;
  run.grasps = read_grasps_file(grasps_file);
  const fs::path beside = grasps_file.parent_path() / "depth.npy";
  const fs::path depth = spec.depth.empty() ? beside : spec.depth;
  if (spec.scorer.kind == ScorerKind::kOnnx || !spec.depth.empty() || fs::exists(beside)) {
    run.depth = render::read_depth_image(depth, run.grasps.intrinsics, "the grasp file's camera",
                                         spec.depth_scale);
    run.depth_file = depth;
  }
  ScorerSpec scorer = spec.scorer;
  scorer.analytic.gripper = run.grasps.gripper;
  std::optional<BuiltScene> built;
  if (scorer.kind == ScorerKind::kAnalytic) {
    built = scene_for(spec.scene, run.grasps);
    for (const auto& o : built->objects) run.object_names.push_back(o.name);
  }
  const render::Scene no_scene;
  GraspScorer scoring(scorer, RandomStream(spec.seed), built ? built->scene : no_scene, run.depth);
  Progress progress("score", run.grasps.grasps.size(),
                    scorer.kind == ScorerKind::kAnalytic && Progress::stderr_is_terminal());
  run.scores = scoring.score(
      run.grasps.grasps, std::vector<std::uint64_t>(run.grasps.ids.begin(), run.grasps.ids.end()),
      &progress);
  run.classes = scoring.classes();
  return run;
}

}  // namespace graspscope::sessions
