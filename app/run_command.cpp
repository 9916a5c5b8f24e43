// graspscope run SESSION.yaml --out DIR: render -> sample -> score -> CEM -> grasp function ->
// figures -> report, into DIR.
#include <optional>

#include "commands.hpp"
#include "scene_options.hpp"
#include "session_run.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct RunOptions {
  std::string session, out;
  std::optional<std::uint64_t> seed;
  bool json = false;
  std::shared_ptr<BackendOption> backend;
  bool force = false;
};

}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a session file (docs/session.md; `graspscope session --defaults` prints every key): "
      "render the scene, sample antipodal seeds, score them, run the cross-entropy method and "
      "compute the grasp function. Writes results.json, session.yaml, the frame files, the "
      "figures (grasps, cem, heatmap, sampling, crops), report.html, timings.json and "
      "manifest.json into --out, and prints the report's path.");
  cmd->add_option("session", o->session, "The session .yaml")->required();
  add_out_option(*cmd, o->out);
  add_seed_option(*cmd, o->seed, "Seed of every random draw (default: the file's `seed`)");
  o->backend = std::make_shared<BackendOption>(*cmd);
  cmd->add_flag("--force", o->force,
                "Run a session estimated to need more than 16 GiB (refused otherwise, with the "
                "estimate)");
  add_json_flag(*cmd, o->json);
  add_threads_option(*cmd);
  cmd->callback([o, cmd, &action] {
    action = [o, cmd] {
      sessions::SessionSpec spec = sessions::read_session_file(o->session);
      o->backend->apply(spec.scene.camera);
      return run_session_folder(std::move(spec), o->seed, o->out, o->json, o->force, "run",
                                recorded_options(*cmd));
    };
  });
}

}  // namespace graspscope::app
