// The session engine: render the scene, sample the seeds, score them, run the cross-entropy
// method and compute the grasp function, returning plain results (export writes them). Bad input
// throws Error; a stage that cannot go on throws SessionFailure naming the stage.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/error.hpp"
#include "graspscope/render/depth_noise.hpp"
#include "graspscope/render/renderer.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/cem.hpp"
#include "graspscope/sessions/grasp_function.hpp"
#include "graspscope/sessions/scene_spec.hpp"
#include "graspscope/sessions/session_spec.hpp"
#include "graspscope/sessions/uniform_sampler.hpp"

namespace graspscope::sessions {

// "stage: reason", for a run that failed on good input (the CLI exits 1).
class GRASPSCOPE_SESSIONS_API SessionFailure : public RunError {
 public:
  SessionFailure(const std::string& stage, const std::string& reason)
      : RunError(std::string(stage).append(": ").append(reason)), stage_(stage) {}
  const std::string& stage() const { return stage_; }

 private:
  std::string stage_;
};

struct StageTiming {
  std::string stage;
  double seconds = 0.0;
};

// The session's second scorer through the CEM from the same seeds.
struct ComparedRun {
  std::string name;
  int classes = 0;
  CemResult cem;
};

struct SessionResults {
  SessionSpec spec;  // as run
  BuiltScene built;
  render::Frame frame;  // noise applied when the session asks for it
  render::DepthNoiseApplied noise;
  AntipodalSample sample;  // the sampler's grasps, edges and diagnostics (empty with seed files)
  std::optional<UniformSample> uniform;  // the seeds, when sampler.kind is uniform
  int classes = 0;                       // of the scorer's distributions
  CemResult cem;
  std::optional<ComparedRun> comparison;  // when the session compares scorers
  std::optional<GraspFunction> grasp_function;
  std::vector<StageTiming> timings;  // scene, render, sample, score, cem, compare, grasp_function
  std::vector<std::string> warnings;
};

GRASPSCOPE_SESSIONS_API SessionResults run_session(const SessionSpec& spec);

}  // namespace graspscope::sessions
