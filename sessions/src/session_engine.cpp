#include "graspscope/sessions/session_engine.hpp"

#include <chrono>
#include <cmath>
#include <memory>

#include "depth_window.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/sessions/grasp_json.hpp"
#include "graspscope/sessions/grasp_scorer.hpp"
#include "session_fields.hpp"

namespace graspscope::sessions {
namespace {

using Clock = std::chrono::steady_clock;

// Independent streams of the session's seed, one per use.
enum Stream : std::uint64_t { kNoiseStream = 1, kSamplerStream, kScorerStream, kCemStream };

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool same_camera(const render::CameraIntrinsics& a, const render::CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && std::abs(a.fx - b.fx) < 1e-9 &&
         std::abs(a.fy - b.fy) < 1e-9 && std::abs(a.cx - b.cx) < 1e-9 &&
         std::abs(a.cy - b.cy) < 1e-9;
}

}  // namespace

SessionResults run_session(const SessionSpec& spec) {
  SessionResults r;
  r.spec = spec;
  check_session(spec);
  spec.cem.validate(spec.file.string());
  const render::CameraIntrinsics& k = spec.scene.camera.intrinsics;
  auto stage = [&r](const char* name, Clock::time_point start) {
    r.timings.push_back({name, seconds_since(start)});
  };

  Clock::time_point start = Clock::now();
  r.built = build_scene(spec.scene);
  for (const auto& o : r.built.objects)
    r.warnings.insert(r.warnings.end(), o.warnings.begin(), o.warnings.end());
  stage("scene", start);

  start = Clock::now();
  r.frame = render::make_renderer(r.built.backend)->render(r.built.scene);
  if (spec.noise) {
    RandomStream noise = RandomStream(spec.seed).substream(kNoiseStream);
    r.noise = render::apply_depth_noise(r.frame.depth, spec.depth_noise, noise);
  }
  stage("render", start);

  start = Clock::now();
  std::vector<Grasp2D> seeds;
  std::vector<std::uint64_t> seed_ids;
  if (!spec.sampler.grasps.empty()) {
    const GraspFile file = read_grasps_file(spec.sampler.grasps);
    if (!same_camera(file.intrinsics, k))
      throw_file_error(spec.sampler.grasps,
                       "its camera differs from the session's scene.camera (the grasps were "
                       "sampled on another image)");
    seeds = file.grasps;
    seed_ids.assign(file.ids.begin(), file.ids.end());
  } else {
    RandomStream sampler = RandomStream(spec.seed).substream(kSamplerStream);
    const cv::Mat mask = spec.sampler.on_mask ? r.frame.mask : cv::Mat();
    if (spec.sampler.kind == SamplerKind::kUniform) {
      r.uniform = sample_uniform_grasps(r.frame.depth, spec.sampler.uniform, spec.cem.seeds,
                                        spec.gripper.max_opening, sampler, mask);
      seeds = r.uniform->grasps;
    } else {
      r.sample = sample_antipodal_grasps(r.frame.depth, k, spec.cem.seeds, spec.sampler.antipodal,
                                         spec.gripper.max_opening, sampler, mask);
      seeds = r.sample.grasps;
    }
    for (std::size_t i = 0; i < seeds.size(); ++i) seed_ids.push_back(i);
    const auto asked = static_cast<std::size_t>(spec.cem.seeds);
    const std::string shortfall =
        r.uniform ? (spec.sampler.uniform.grid ? "" : r.uniform->shortfall(asked))
                  : r.sample.diagnostics.shortfall(asked);
    if (!shortfall.empty() && !seeds.empty()) r.warnings.push_back("cem.seeds: " + shortfall);
  }
  if (seeds.empty())
    throw SessionFailure("sample", r.uniform
                                       ? "no uniform grasps: " + r.uniform->summary()
                                       : "no antipodal grasps: " + r.sample.diagnostics.summary());
  stage("sample", start);

  const cv::Mat& mask = r.frame.mask;
  const bool use_mask = spec.sampler.on_mask && !mask.empty();
  auto accept = [&](const Grasp2D& g) {
    const long x = std::lround(g.center.x()), y = std::lround(g.center.y());
    if (x < 0 || y < 0 || x >= k.width || y >= k.height) return false;
    return !use_mask || on_mask(mask, static_cast<int>(y), static_cast<int>(x));
  };
  // The CEM from the seeds with one scorer; both scorers of a comparison draw from the same
  // stream, so that they differ by their scores alone.
  auto cem_with = [&](GraspScorer& scorer, const char* stage_name) {
    RandomStream cem_random = RandomStream(spec.seed).substream(kCemStream);
    try {
      return run_cem(
          seeds, seed_ids, spec.cem, k, spec.gripper.max_opening,
          [&](const std::vector<Grasp2D>& g, const std::vector<std::uint64_t>& ids) {
            std::vector<Quality> q;
            for (GraspScore& s : scorer.score(g, ids)) q.push_back(std::move(s.quality));
            return q;
          },
          accept, cem_random);
    } catch (const Error&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw SessionFailure(stage_name, e.what());
    }
  };
  start = Clock::now();
  const RandomStream scorer_random = RandomStream(spec.seed).substream(kScorerStream);
  GraspScorer scorer(spec.scorer, scorer_random, r.built.scene, r.frame.depth);
  r.cem = cem_with(scorer, "cem");
  for (const std::string& line : cem_shortfalls(r.cem, spec.cem)) r.warnings.push_back(line);
  r.classes = scorer.classes();
  r.timings.push_back({"score", scorer.seconds()});
  r.timings.push_back({"cem", seconds_since(start) - scorer.seconds()});
  if (spec.compare) {
    start = Clock::now();
    GraspScorer second(spec.compare_scorer, scorer_random, r.built.scene, r.frame.depth);
    r.comparison = ComparedRun{spec.compare_scorer.display_name(), 0, cem_with(second, "compare")};
    r.comparison->classes = second.classes();
    for (const std::string& line : cem_shortfalls(r.comparison->cem, spec.cem))
      r.warnings.push_back("compare: " + line);
    stage("compare", start);
  }

  if (spec.grasp_function.enabled && spec.scorer.kind == ScorerKind::kPredictions) {
    r.warnings.push_back(
        "grasp_function: skipped, a predictions file scores only the grasps it lists");
  } else if (spec.grasp_function.enabled) {
    start = Clock::now();
    r.grasp_function =
        compute_grasp_function(r.frame.depth, use_mask ? mask : cv::Mat(), k, spec.grasp_function,
                               spec.gripper.max_opening, spec.sampler.antipodal,
                               [&](const std::vector<Grasp2D>& g) { return scorer.expected(g); });
    stage("grasp_function", start);
  }
  return r;
}

}  // namespace graspscope::sessions
