#include "graspscope/export/score_job.hpp"

#include "graspscope/core/npy.hpp"
#include "graspscope/overlays/quality_figure.hpp"
#include "graspscope/sessions/grasp_json.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;

nlohmann::json scorer_json(const sessions::ScoreSpec& spec, const sessions::ScoreRun& run) {
  const sessions::ScorerSpec& s = spec.scorer;
  const std::string outputs = sessions::model_outputs_name(
      s.kind == sessions::ScorerKind::kOnnx ? s.network.output : s.prediction_outputs);
  switch (s.kind) {
    case sessions::ScorerKind::kAnalytic: {
      const auto& m = s.analytic.metric;
      const auto& u = s.analytic.uncertainty;
      return {{"kind", "analytic"},
              {"metric", "robust_ferrari_canny"},
              {"scene", spec.scene.string()},
              {"friction", m.friction},
              {"cone_facets", m.cone_facets},
              {"soft_fingers", m.soft_fingers},
              {"finger_radius", m.finger_radius},
              {"torque_scale", m.torque_scale > 0 ? nlohmann::json(m.torque_scale)
                                                  : nlohmann::json("object default")},
              {"samples", u.samples},
              {"grasp_sigma_t", u.grasp_translation_sigma},
              {"grasp_sigma_r", u.grasp_rotation_sigma},
              {"object_sigma_t", u.object_translation_sigma},
              {"object_sigma_r", u.object_rotation_sigma},
              {"friction_sigma", u.friction_sigma},
              {"bin_edges", s.analytic.bins.edges},
              {"seed", spec.seed}};
    }
    case sessions::ScorerKind::kOnnx: {
      const auto& n = s.network;
      return {{"kind", "network"},
              {"model", s.model.string()},
              {"depth", run.depth_file.string()},
              {"classes", run.classes},
              {"image_input", n.image_input},
              {"pose_input", n.pose_input},
              {"layout", n.layout == sessions::ImageLayout::kNhwc ? "nhwc" : "nchw"},
              {"image_mean", n.image_mean},
              {"image_std", n.image_std},
              {"pose_mean", n.pose_mean},
              {"pose_std", n.pose_std},
              {"outputs", outputs}};
    }
    case sessions::ScorerKind::kPredictions:
      break;
  }
  return {{"kind", "predictions"}, {"file", s.predictions.string()}, {"outputs", outputs}};
}

ScoreSummary run_score_job(const fs::path& grasps_file, const sessions::ScoreSpec& spec,
                           const fs::path& out, Manifest& manifest) {
  const sessions::ScoreRun run = sessions::run_score(grasps_file, spec);
  ScoreSummary summary;
  summary.scorer = scorer_json(spec, run);
  manifest.begin(out);
  summary.qualities = write_qualities_file(run.grasps.ids, run.scores, summary.scorer,
                                           run.object_names, out, manifest);
  if (!run.depth.empty()) {
    std::vector<double> expected;
    for (const auto& s : run.scores) expected.push_back(s.quality.expected);
    overlays::write_quality_figure(run.depth, run.grasps.grasps, expected, run.grasps.intrinsics,
                                   run.grasps.gripper, {}, out / "qualities.png");
    manifest.add("qualities.png", "grasps on the depth image coloured by expected quality");
    // What `graspscope figure grasps --in qualities.json` redraws qualities.png from.
    sessions::write_grasps_file(run.grasps, out / "grasps.json");
    manifest.add("grasps.json", "the grasps scored (as GRASPS.json), for redrawing the figure");
    cv::Mat depth = run.depth.isContinuous() ? run.depth : run.depth.clone();
    write_npy(out / "depth.npy", NpyType::kFloat32,
              {static_cast<std::size_t>(depth.rows), static_cast<std::size_t>(depth.cols)},
              depth.data);
    manifest.add("depth.npy", "the depth image scored on (float32 H x W, metres)");
  }
  manifest.write(out);
  return summary;
}

}  // namespace graspscope::exporting
