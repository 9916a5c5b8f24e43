// graspscope session: the session file's reference - every key with its default (--defaults), or
// a file checked and shown as it would run (--check).
#include <iostream>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/sessions/session_spec.hpp"

namespace graspscope::app {
namespace {

struct SessionOptions {
  bool defaults = false;
  std::string check;
};

}  // namespace

void add_session_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<SessionOptions>();
  CLI::App* cmd = app.add_subcommand(
      "session",
      "Session files: --defaults prints a complete commented file of every key at its default "
      "(with units and ranges); --check FILE validates a file and prints it resolved, as `run` "
      "would run it.");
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
      std::cout << sessions::session_yaml(sessions::read_session_file(o->check));
      return 0;
    };
  });
}

}  // namespace graspscope::app
