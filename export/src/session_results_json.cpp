#include "session_results_json.hpp"

#include "graspscope/render/camera_json.hpp"
#include "graspscope/sessions/grasp_json.hpp"

namespace graspscope::exporting {
namespace {

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json matrix_rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) rows.push_back(vector_json(m.row(r).transpose()));
  return rows;
}

nlohmann::json candidate_json(const sessions::CemCandidate& c, const render::CameraIntrinsics& k) {
  return {{"id", c.id},
          {"grasp", sessions::grasp_json(c.grasp, k)},
          {"distribution", c.quality.p},
          {"expected", c.quality.expected},
          {"class", c.quality.most_likely},
          {"elite", c.elite},
          {"outlier", c.outlier}};
}

nlohmann::json mixture_json(const sessions::CemMixture& m) {
  nlohmann::json means = nlohmann::json::array(), covariances = nlohmann::json::array();
  for (const auto& mean : m.means) means.push_back(vector_json(mean));
  for (const auto& cov : m.covariances) covariances.push_back(matrix_rows(cov));
  return {{"features", {"p1x", "p1y", "p2x", "p2y", "depth"}},
          {"feature_mean", vector_json(m.feature_mean)},
          {"feature_std", vector_json(m.feature_std)},
          {"weights", m.standardised.weights},
          {"means", means},
          {"covariances", covariances},
          {"em_iterations", m.standardised.iterations},
          {"converged", m.standardised.converged},
          {"mean_log_likelihood", m.standardised.mean_log_likelihood}};
}

nlohmann::json grasp_function_json(const sessions::GraspFunction& f, const nlohmann::json& files) {
  return {
      {"step", f.step},
      {"origin", {f.origin.x(), f.origin.y()}},
      {"rows", f.raw.rows},
      {"cols", f.raw.cols},
      {"grasps_scored", f.grasps_scored},
      {"grasp_depth", f.grasp_depth},
      {"sigma_px", f.sigma_px},
      {"raw_peak", {{"pixel", {f.raw_peak.x(), f.raw_peak.y()}}, {"expected", f.raw_peak_value}}},
      {"smoothed_peak",
       {{"pixel", {f.smoothed_peak.x(), f.smoothed_peak.y()}},
        {"expected", f.smoothed_peak_value}}},
      {"files", files}};
}

nlohmann::json iterations_json(const sessions::CemResult& cem, const render::CameraIntrinsics& k) {
  nlohmann::json iterations = nlohmann::json::array();
  for (const auto& it : cem.iterations) {
    nlohmann::json candidates = nlohmann::json::array();
    for (const auto& c : it.candidates) candidates.push_back(candidate_json(c, k));
    iterations.push_back({{"index", it.index},
                          {"candidates", candidates},
                          {"gmm", it.mixture ? mixture_json(*it.mixture) : nlohmann::json()},
                          {"rejected_draws", it.rejected_draws},
                          {"unplaced", it.unplaced},
                          {"guard_kept_all", it.guard_kept_all}});
  }
  return iterations;
}

nlohmann::json best_json(const sessions::CemResult& cem, const render::CameraIntrinsics& k) {
  nlohmann::json best = candidate_json(cem.best(), k);
  best["iteration"] = cem.best_iteration;
  return best;
}

nlohmann::json scorer_json(const std::string& name, const sessions::ScorerSpec& spec, int classes) {
  return {{"name", name},
          {"kind", sessions::scorer_kind_name(spec.kind)},
          {"classes", classes},
          {"class_values", sessions::class_values(classes)}};
}

}  // namespace

nlohmann::json session_results_json(const sessions::SessionResults& r,
                                    const nlohmann::json& files) {
  const render::CameraIntrinsics& k = r.built.scene.intrinsics;
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : r.built.objects)
    objects.push_back({{"name", o.name},
                       {"mesh", std::filesystem::absolute(o.mesh).lexically_normal().string()},
                       {"stable_pose", o.stable_pose},
                       {"as_modelled", o.as_modelled},
                       {"mass", o.mass.mass},
                       {"vertices", o.vertex_count},
                       {"triangles", o.triangle_count}});
  nlohmann::json sampler = r.uniform ? r.uniform->to_json() : r.sample.diagnostics.to_json();
  sampler["edges"] = files.contains("sampler_edges") ? files["sampler_edges"] : nlohmann::json();
  return {{"schema", "graspscope.results/1"},
          {"seed", r.spec.seed},
          {"session", sessions::session_json(r.spec)},
          {"camera", render::camera_json(k, r.built.scene.camera_pose)},
          {"gripper", sessions::gripper_json(r.spec.gripper)},
          {"scorer", scorer_json(r.spec.scorer.display_name(), r.spec.scorer, r.classes)},
          {"objects", objects},
          {"noise",
           {{"applied", r.spec.noise},
            {"gamma_factor", r.noise.gamma_factor},
            {"gp_applied", r.noise.gp_applied}}},
          {"sampler", sampler},
          {"iterations", iterations_json(r.cem, k)},
          {"best", best_json(r.cem, k)},
          {"comparison",
           r.comparison
               ? nlohmann::json{{"scorer", scorer_json(r.comparison->name, r.spec.compare_scorer,
                                                       r.comparison->classes)},
                                {"iterations", iterations_json(r.comparison->cem, k)},
                                {"best", best_json(r.comparison->cem, k)}}
               : nlohmann::json()},
          {"grasp_function", r.grasp_function
                                 ? grasp_function_json(*r.grasp_function, files["grasp_function"])
                                 : nlohmann::json()},
          {"frame", files["frame"]},
          {"warnings", r.warnings}};
}

}  // namespace graspscope::exporting
