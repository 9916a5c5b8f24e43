// `graspscope batch --defaults`: a commented batch file of every key that runs as printed.
#include "graspscope/batch/batch_spec.hpp"

namespace graspscope::batch {

std::string batch_defaults_yaml(const std::filesystem::path& assets) {
  const std::string meshes = (assets / "meshes").string();
  return "# A graspscope batch: every object x stable pose x scorer x seed through one session,\n"
         "# and lists of audits and confusions. Each item runs into DIR/items/ID (ID: a hash of\n"
         "# what it runs), so a rerun skips complete items. Paths are relative to this file.\n"
         "# Run it with `graspscope batch BATCH.yaml --out DIR` (docs/batch.md).\n"
         "session:                          # the session template: any session file's keys\n"
         "                                  # (docs/session.md), or the path of a session file\n"
         "  scene:\n"
         "    camera: {height: 0.7}         # the scene's camera and table; objects come below\n"
         "  cem: {seeds: 100, samples: 50, iterations: 3}\n"
         "  grasp_function: {enabled: false}\n"
         "objects:                          # one item per mesh (and pose), or per scene file\n"
         "  - mesh: '" +
         meshes +
         "/*.obj'  # a glob; any object key of a session (scale, ...)\n"
         "    stable_pose: [0, 1]           # one pose or a list: one item each\n"
         "  - mesh: '" +
         meshes +
         "/cylinder.stl'\n"
         "# - scene: scenes/table.yaml      # a session or scene file: its whole scene as one "
         "item\n"
         "scorers:                          # the keys of a session's scorer: (default: the\n"
         "                                  # template's scorer)\n"
         "  - {name: robust, kind: analytic}\n"
         "  - {name: nominal, kind: analytic, analytic: {samples: 1, grasp_sigma_t: 0,\n"
         "     grasp_sigma_r: 0, object_sigma_t: 0, object_sigma_r: 0, friction_sigma: 0}}\n"
         "# - {name: gqcnn, kind: onnx, onnx: {model: models/gqcnn.onnx}}\n"
         "seeds: [0, 1]                     # one item per seed (default: the template's seed)\n"
         "# audits:                         # `graspscope audit` of each dataset: its options\n"
         "#   - {dataset: datasets/dexnet_part, metric: robust_ferrari_canny, method: jenks}\n"
         "# confusions:                     # `graspscope confusion` of each model: its options\n"
         "#   - {name: GUANT, truth: labels.npy, pred: guant_probabilities.npy, classes: 6}\n";
}

}  // namespace graspscope::batch
