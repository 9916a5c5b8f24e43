// graspscope demo: renders the demo scene of assets/ (several objects on a table) and says where
// its outputs are.
#include <iostream>

#include "asset_dir.hpp"
#include "commands.hpp"
#include "graspscope/export/render_job.hpp"

namespace graspscope::app {
namespace {

int run(const std::string& out, bool json) {
  const std::filesystem::path scene_file = asset_dir() / "demo" / "scene.yaml";
  const sessions::BuiltScene built = sessions::build_scene(sessions::read_scene_file(scene_file));
  Manifest manifest("demo", {{"scene", scene_file.string()}}, 0);
  exporting::RenderJob job;
  const auto summary = exporting::run_render_job(built, job, out, manifest);
  if (json) {
    nlohmann::json report = summary.to_json();
    report["out"] = out;
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  for (const auto& w : summary.warnings) std::cerr << "graspscope: warning: " << w << "\n";
  std::cout << "graspscope demo: rendered " << built.objects.size() << " objects from "
            << scene_file.string() << " with " << summary.renderer << "\n";
  for (const auto& artifact : manifest.artifacts()) {
    std::cout << "  " << (std::filesystem::path(out) / artifact["path"].get<std::string>()).string()
              << "  " << artifact["kind"].get<std::string>() << "\n";
  }
  std::cout << "  " << (std::filesystem::path(out) / "manifest.json").string()
            << "  what made them\n";
  return 0;
}

}  // namespace

void add_demo_command(CLI::App& app, Action& action) {
  auto out = std::make_shared<std::string>("out/demo");
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("demo",
                                     "Render the demo scene of assets/demo/scene.yaml (several "
                                     "objects on a table) and list the files written");
  cmd->add_option("--out", *out, "Output folder")->capture_default_str();
  cmd->add_flag("--json", *json, "Print a machine-readable summary on stdout");
  cmd->callback([out, json, &action] { action = [out, json] { return run(*out, *json); }; });
}

}  // namespace graspscope::app
