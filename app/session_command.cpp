// graspscope session: the session file's reference - every key with its default (--defaults), or
// a file checked and shown as it would run (--check).
#include <iostream>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/numeric_file.hpp"
#include "graspscope/sessions/grasp_json.hpp"
#include "graspscope/sessions/network_scorer.hpp"
#include "graspscope/sessions/scene_spec.hpp"
#include "graspscope/sessions/session_spec.hpp"

namespace graspscope::app {
namespace {

struct SessionOptions {
  bool defaults = false;
  std::string check;
};

// What `run` would refuse before it renders: every mesh loaded (a missing, FIFO or broken one)
// and its stable poses found (stable_pose in range), each model imported and run once on dummy
// crops, each predictions or seed-grasps file read.
void check_inputs(const sessions::SessionSpec& spec) {
  sessions::build_scene(spec.scene);
  std::vector<const sessions::ScorerSpec*> scorers = {&spec.scorer};
  if (spec.compare) scorers.push_back(&spec.compare_scorer);
  for (const sessions::ScorerSpec* scorer : scorers) {
    if (scorer->kind == sessions::ScorerKind::kOnnx)
      sessions::NetworkScorer(scorer->model, scorer->network);
    if (scorer->kind == sessions::ScorerKind::kPredictions) read_numeric_table(scorer->predictions);
  }
  if (!spec.sampler.grasps.empty()) sessions::read_grasps_file(spec.sampler.grasps);
}

}  // namespace

void add_session_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<SessionOptions>();
  CLI::App* cmd = app.add_subcommand(
      "session",
      "Session files: --defaults prints a complete commented file of every key at its default "
      "(with units and ranges); --check FILE validates a file and prints it resolved, as `run` "
      "would run it: every check that needs no rendering (meshes and their stable poses, "
      "models, predictions and seed grasps files).");
  auto* defaults = cmd->add_flag("--defaults", o->defaults, "Print every key at its default");
  cmd->add_option("--check", o->check, "Validate this session file and print it resolved")
      ->excludes(defaults);
  cmd->callback([o, &action] {
    action = [o] {
      if (o->defaults) {
        std::cout << sessions::session_defaults_yaml();
        return 0;
      }
      if (o->check.empty()) throw Error("give --defaults or --check FILE");
      const sessions::SessionSpec spec = sessions::read_session_file(o->check);
      check_inputs(spec);
      std::cout << sessions::session_yaml(spec);
      return 0;
    };
  });
}

}  // namespace graspscope::app
