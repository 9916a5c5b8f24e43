// A session: the scene, the gripper, the sampler, the scorer, the cross-entropy method, the grasp
// function and the outputs, as one YAML file describes them. Every key has a default, a unit and
// a range; reading names the file, line and key path of anything wrong, with a "did you mean".
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspscope/render/depth_noise.hpp"
#include "graspscope/sessions/analytic_scorer.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/gaussian_mixture.hpp"
#include "graspscope/sessions/gripper.hpp"
#include "graspscope/sessions/network_scorer.hpp"
#include "graspscope/sessions/scene_spec.hpp"

namespace graspscope::sessions {

struct SamplerSpec {
  AntipodalSamplerOptions antipodal;  // its gripper_width is the gripper's max_opening
  bool on_mask = true;                // sample only edges on the objects' mask
  // Seeds from a grasps.json (as `sample` writes it) instead of sampling; empty: sample.
  std::filesystem::path grasps;
};

enum class ScorerKind { kAnalytic, kOnnx, kPredictions };
const char* scorer_kind_name(ScorerKind kind);  // "analytic", "onnx", "predictions"

struct ScorerSpec {
  std::string name;  // in figures and reports; empty: the kind
  ScorerKind kind = ScorerKind::kAnalytic;
  AnalyticScorerOptions analytic;  // its gripper is the session's
  std::filesystem::path model;     // onnx
  NetworkOptions network;
  std::filesystem::path predictions;  // predictions: .npy/.csv by grasp id
  ModelOutputs prediction_outputs = ModelOutputs::kProbabilities;
  std::string display_name() const;  // name, or the kind
};

// The outlier guard for thesis Figure 5.6b: an elite needs at least min_support other elites
// whose centres lie within radius pixels of its own (a local consensus), else it is dropped
// before the mixture is fitted.
struct OutlierGuard {
  bool enabled = false;
  double radius = 20.0;  // pixels
  int min_support = 2;
};

// Defaults: the thesis's configuration (grasp_ucl's cfg/grasp.yaml, after gqcnn's
// CrossEntropyRobustGraspingPolicy).
struct CemOptions {
  int seeds = 200;                  // M antipodal seeds
  int samples = 50;                 // candidates drawn from the mixture per iteration
  int iterations = 3;               // I
  double elite_fraction = 0.25;     // N = ceil(fraction * candidates) elites refit the mixture
  double component_fraction = 0.4;  // P = ceil(fraction * N) components
  int max_resamples = 100;          // draws per candidate until its centre is on the mask
  GaussianMixtureOptions mixture;   // components set per iteration from component_fraction
  OutlierGuard outlier_guard;
  void validate(const std::string& source) const;
};

// E over image positions (thesis Figure 3.5): grasps on a grid of centres, the best of `angles`
// jaw angles per position (or the one angle `angle` when angles is 0), smoothed by the gripper
// pose uncertainty, a Gaussian of sigma metres converted to pixels at the grasp depth.
struct GraspFunctionOptions {
  bool enabled = true;
  int step = 8;                    // pixels between grid centres
  int angles = 8;                  // k * pi / angles; 0: only `angle`
  double angle = 0.0;              // radians, used when angles is 0
  double depth_offset = 0.02;      // metres below the surface at the centre
  double sigma = 0.005;            // metres in the image plane
  bool include_off_object = true;  // smooth over off-object grasps too (the thesis's hindsight)
};

struct OutputSpec {
  std::vector<std::string> formats = {"png"};  // figure files: png, svg, pdf
  int dpi = 150;
  std::string quality_cmap = "viridis";
  bool frame_files = true;  // depth.npy, depth.png, color.png, mask, camera files
};

struct SessionSpec {
  std::filesystem::path file;  // the session file, for messages ("" when built in code)
  std::uint64_t seed = 0;
  SceneSpec scene;
  bool noise = false;  // apply the depth noise to the rendered depth
  render::DepthNoise depth_noise;
  Gripper gripper;
  SamplerSpec sampler;
  ScorerSpec scorer;
  // A second scorer through the CEM from the same seeds, drawn beside the first (thesis Figures
  // 5.7, 5.8).
  bool compare = false;
  ScorerSpec compare_scorer;
  CemOptions cem;
  GraspFunctionOptions grasp_function;
  OutputSpec outputs;
};

// Reads and validates a session file; paths in it are relative to its folder. The scene section
// is required, every other key has its default. Error: "FILE:LINE: key.path: what was found and
// what was expected".
SessionSpec read_session_file(const std::filesystem::path& path);

// A complete commented session file of every key at its default (`graspscope session
// --defaults`).
std::string session_defaults_yaml();

// The resolved session (every key, paths absolute) as YAML, or only its `scene:` section.
std::string session_yaml(const SessionSpec& spec, bool scene_only = false);
// ... and as JSON, for results.json.
nlohmann::json session_json(const SessionSpec& spec);

}  // namespace graspscope::sessions
