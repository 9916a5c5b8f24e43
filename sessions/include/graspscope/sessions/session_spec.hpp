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
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/cem.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp_function.hpp"
#include "graspscope/sessions/gripper.hpp"
#include "graspscope/sessions/scene_spec.hpp"
#include "graspscope/sessions/scorer_spec.hpp"
#include "graspscope/sessions/uniform_sampler.hpp"

namespace YAML {
class Node;
}

namespace graspscope::sessions {

struct SamplerSpec {
  SamplerKind kind = SamplerKind::kAntipodal;
  AntipodalSamplerOptions antipodal;  // its opening is the gripper's max_opening
  UniformSamplerOptions uniform;      // cem.seeds random centres when not on a grid
  bool on_mask = true;                // sample only edges on the objects' mask
  // Seeds from a grasps.json (as `sample` writes it) instead of sampling; empty: sample.
  std::filesystem::path grasps;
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
GRASPSCOPE_SESSIONS_API SessionSpec read_session_file(const std::filesystem::path& path);
// The same from a mapping already parsed (yaml-cpp), as `file` would hold it: paths relative to
// file's folder, messages naming file and the lines the nodes were read from. A batch file
// composes each item's session from its own nodes this way.
GRASPSCOPE_SESSIONS_API SessionSpec read_session_node(const YAML::Node& root,
                                                      const std::filesystem::path& file);

// A complete commented session file of every key at its default (`graspscope session
// --defaults`).
GRASPSCOPE_SESSIONS_API std::string session_defaults_yaml();

// The resolved session (every key, paths absolute) as YAML, or only its `scene:` section.
GRASPSCOPE_SESSIONS_API std::string session_yaml(const SessionSpec& spec, bool scene_only = false);
// ... and as JSON, for results.json.
GRASPSCOPE_SESSIONS_API nlohmann::json session_json(const SessionSpec& spec);

}  // namespace graspscope::sessions
