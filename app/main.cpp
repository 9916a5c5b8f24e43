// graspscope: headless visualisation and labelling for parallel-jaw grasping under uncertainty.
// Exit codes: 0 done, 1 the run failed, 2 bad input or usage.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "graspscope: render objects off-screen into metric depth, sample and check parallel-jaw "
      "grasps, score them (analytic robust Ferrari-Canny, ONNX networks, predictions files), "
      "run sessions through the cross-entropy method with iteration snapshots, "
      "bin grasp metrics into quality classes, audit Dex-Net datasets, evaluate binned models "
      "with confusion matrices, write datasets and figures.\n"
      "Units: metres, radians (degrees where an option says so), pixels. Exit codes: 0 done, 1 "
      "the run failed, 2 bad input or usage."};
  app.set_version_flag("--version", graspscope::version());
  app.require_subcommand(1);
  graspscope::app::Action action;
  graspscope::app::add_render_command(app, action);
  graspscope::app::add_sample_command(app, action);
  graspscope::app::add_epsilon_command(app, action);
  graspscope::app::add_score_command(app, action);
  graspscope::app::add_bins_command(app, action);
  graspscope::app::add_audit_command(app, action);
  graspscope::app::add_confusion_command(app, action);
  graspscope::app::add_run_command(app, action);
  graspscope::app::add_session_command(app, action);
  graspscope::app::add_figure_command(app, action);
  graspscope::app::add_demo_command(app, action);
  graspscope::app::add_serve_command(app, action);
  graspscope::app::add_labels_command(app, action);
  graspscope::app::add_batch_command(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "graspscope: %s (see graspscope --help)\n",
                 graspscope::printable_line(e.what()).c_str());
    return 2;
  } catch (const graspscope::Error& e) {  // an option's value that its rule refuses
    std::fprintf(stderr, "graspscope: error: %s\n", e.what());
    return 2;
  }
  try {
    return action();
  } catch (const graspscope::Error& e) {
    std::fprintf(stderr, "graspscope: error: %s\n", e.what());
    return 2;
  } catch (const graspscope::RunError& e) {
    std::fprintf(stderr, "graspscope: failed: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    // Failures not (yet) thrown as RunError, and bugs (InvariantError, bad_alloc), end the run
    // as well: reported as one, on one line.
    std::fprintf(stderr, "graspscope: failed: %s\n", graspscope::RunError(e.what()).what());
    return 1;
  }
}
