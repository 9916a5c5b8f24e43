// graspscope demo: runs assets/sessions/demo.yaml (six objects, the analytic scorer, the CEM) with
// no other input and prints the path of its report.
#include <optional>

#include "asset_dir.hpp"
#include "commands.hpp"
#include "scene_options.hpp"
#include "session_run.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct DemoOptions {
  std::string out = "out/demo";
  std::optional<std::uint64_t> seed;
  bool json = false;
  std::shared_ptr<BackendOption> backend;
};

}  // namespace

void add_demo_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Run the demo session assets/sessions/demo.yaml (six objects on a table, 200 antipodal "
      "seeds, robust analytic scoring, three CEM iterations, the grasp function) and print the "
      "path of its report.html");
  add_out_option(*cmd, o->out, "Output folder")->required(false)->capture_default_str();
  add_seed_option(*cmd, o->seed, "Seed (default: the session's, 0)");
  o->backend = std::make_shared<BackendOption>(*cmd);
  add_json_flag(*cmd, o->json);
  add_threads_option(*cmd);
  cmd->callback([o, cmd, &action] {
    action = [o, cmd] {
      sessions::SessionSpec spec =
          sessions::read_session_file(asset_dir() / "sessions" / "demo.yaml");
      o->backend->apply(spec.scene.camera);
      return run_session_folder(std::move(spec), o->seed, o->out, o->json, false, "demo",
                                recorded_options(*cmd));
    };
  });
}

}  // namespace graspscope::app
