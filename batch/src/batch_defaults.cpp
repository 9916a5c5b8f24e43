// `graspscope batch --defaults`: a commented batch file of every key that runs as printed.
#include <string_view>

#include "graspscope/batch/batch_spec.hpp"

namespace graspscope::batch {
namespace {

// MESHES stands for the project's mesh folder.
constexpr std::string_view kExample =
    R"(# A graspscope batch: every object x stable pose x scorer x seed through one session,
# and lists of audits and confusions. Each item runs into DIR/items/ID (ID: a hash of
# what it runs), so a rerun skips complete items. Paths are relative to this file.
# Run it with `graspscope batch BATCH.yaml --out DIR` (docs/batch.md).
session:                          # the session template: any session file's keys
                                  # (docs/session.md), or the path of a session file
  scene:
    camera: {height: 0.7}         # the scene's camera and table; objects come below
  cem: {seeds: 100, samples: 50, iterations: 3}
  grasp_function: {enabled: false}
objects:                          # one item per mesh (and pose), or per scene file
  - mesh: 'MESHES/*.off'          # a glob; any object key of a session (scale, ...)
  - mesh: 'MESHES/mug.obj'
    stable_pose: [0, 2]           # one pose or a list: one item each (2: upright)
  - mesh: 'MESHES/cylinder.stl'
# - scene: scenes/table.yaml      # a session or scene file: its whole scene as one item
scorers:                          # the keys of a session's scorer: (default: the
                                  # template's scorer)
  - {name: robust, kind: analytic}
  - {name: nominal, kind: analytic, analytic: {samples: 1, grasp_sigma_t: 0,
     grasp_sigma_r: 0, object_sigma_t: 0, object_sigma_r: 0, friction_sigma: 0}}
# - {name: gqcnn, kind: onnx, onnx: {model: models/gqcnn.onnx}}
seeds: [0, 1]                     # one item per seed (default: the template's seed)
# audits:                         # `graspscope audit` of each dataset: its options
#   - {dataset: datasets/dexnet_part, metric: robust_ferrari_canny, method: jenks}
# confusions:                     # `graspscope confusion` of each model: its options
#   - {name: GUANT, truth: labels.npy, pred: guant_probabilities.npy, classes: 6}
)";

}  // namespace

std::string batch_defaults_yaml(const std::filesystem::path& assets) {
  const std::string meshes = (assets / "meshes").string();
  std::string text(kExample);
  for (std::size_t at = 0; (at = text.find("MESHES", at)) != std::string::npos; at += meshes.size())
    text.replace(at, 6, meshes);
  return text;
}

}  // namespace graspscope::batch
