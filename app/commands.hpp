// The subcommands of the graspscope executable; each lives in its own file and only parses
// options and calls the libraries.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace graspscope::app {

// A subcommand's work, run after parsing; returns the process exit code.
using Action = std::function<int()>;

void add_render_command(CLI::App& app, Action& action);
void add_demo_command(CLI::App& app, Action& action);
void add_sample_command(CLI::App& app, Action& action);
void add_epsilon_command(CLI::App& app, Action& action);
void add_score_command(CLI::App& app, Action& action);
void add_bins_command(CLI::App& app, Action& action);
void add_audit_command(CLI::App& app, Action& action);
void add_confusion_command(CLI::App& app, Action& action);
void add_run_command(CLI::App& app, Action& action);
void add_session_command(CLI::App& app, Action& action);
void add_figure_command(CLI::App& app, Action& action);
void add_serve_command(CLI::App& app, Action& action);
void add_labels_command(CLI::App& app, Action& action);
void add_batch_command(CLI::App& app, Action& action);

}  // namespace graspscope::app
