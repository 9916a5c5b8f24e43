// The rules of graspscope's options, stated once: a visitor walks an options struct's fields
// with each one's key, default (the field's value), unit, range and help. The session file's
// reader, its commented defaults, its YAML and JSON, and the command-line options of `sample`,
// `score` and `epsilon` are visitors of the same walks.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/ferrari_canny.hpp"
#include "graspscope/sessions/grasp_quality.hpp"
#include "graspscope/sessions/gripper.hpp"
#include "graspscope/sessions/network_scorer.hpp"
#include "graspscope/sessions/robust_epsilon.hpp"
#include "graspscope/sessions/scene_spec.hpp"
#include "graspscope/sessions/uniform_sampler.hpp"

namespace graspscope::sessions {

// What a number may be: its unit ("m", "px", "deg", "rad", "" for none) and its range.
struct GRASPSCOPE_SESSIONS_API NumberRule {
  const char* help = "";
  const char* unit = "";
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // lo itself is out of range
  // "metres > 0", "pixels in [1, 64]": the unit and range in words.
  std::string expected(bool integer) const;
  bool admits(double value) const;
};

class GRASPSCOPE_SESSIONS_API OptionVisitor {
 public:
  virtual ~OptionVisitor() = default;
  // A mapping under key, whose fields body visits.
  virtual void section(const char* key, const char* help, const std::function<void()>& body) = 0;
  virtual void number(const char* key, double& value, const NumberRule& rule) = 0;
  virtual void integer(const char* key, int& value, const NumberRule& rule) = 0;
  virtual void seed(const char* key, std::uint64_t& value, const char* help) = 0;
  virtual void flag(const char* key, bool& value, const char* help) = 0;
  virtual void text(const char* key, std::string& value, const char* help) = 0;
  virtual void choice(const char* key, std::string& value, const std::vector<std::string>& allowed,
                      const char* help) = 0;
  // A list of choices (e.g. figure formats), at least one.
  virtual void choices(const char* key, std::vector<std::string>& values,
                       const std::vector<std::string>& allowed, const char* help) = 0;
  // A file path, relative to the session file's folder in the file; empty when optional and
  // not given.
  virtual void path(const char* key, std::filesystem::path& value, bool required,
                    const char* help) = 0;
  // `count` numbers when count > 0, else any number of them (ascending when `ascending`).
  virtual void numbers(const char* key, std::vector<double>& values, std::size_t count,
                       bool ascending, const NumberRule& rule) = 0;
  // The scene's objects: a list of at least one mapping, each visited by body.
  virtual void objects(const char* key, std::vector<ObjectSpec>& objects, const char* help,
                       const std::function<void(ObjectSpec&)>& body) = 0;
};

// The walks of the option groups that the session file and the command line share.
// The camera's height (when no pose is given), its intrinsics and the renderer back end.
GRASPSCOPE_SESSIONS_API void visit_camera(OptionVisitor& visitor, CameraSpec& camera);
// The renderer back end alone (`run` and `demo` override the session file's with --backend).
GRASPSCOPE_SESSIONS_API void visit_render_backend(OptionVisitor& visitor,
                                                  render::RenderBackend& backend);
GRASPSCOPE_SESSIONS_API void visit_gripper(OptionVisitor& visitor, Gripper& gripper);
// Every antipodal sampler key but the opening, which is the gripper's.
GRASPSCOPE_SESSIONS_API void visit_antipodal_sampler(OptionVisitor& visitor,
                                                     AntipodalSamplerOptions& options);
GRASPSCOPE_SESSIONS_API void visit_uniform_sampler(OptionVisitor& visitor,
                                                   UniformSamplerOptions& options);
GRASPSCOPE_SESSIONS_API void visit_ferrari_canny(OptionVisitor& visitor,
                                                 FerrariCannyParams& params);
GRASPSCOPE_SESSIONS_API void visit_pose_uncertainty(OptionVisitor& visitor,
                                                    PoseUncertainty& uncertainty);
// The edges that bin the robust epsilon into quality classes.
GRASPSCOPE_SESSIONS_API void visit_metric_bins(OptionVisitor& visitor, MetricBins& bins);
// The network's inputs, normalisation, batch and outputs (not the model file).
GRASPSCOPE_SESSIONS_API void visit_network(OptionVisitor& visitor, NetworkOptions& options);

}  // namespace graspscope::sessions
