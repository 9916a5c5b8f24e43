#include "shared_options.hpp"

#include "graspscope/core/parallel.hpp"

namespace graspscope::app {

CLI::Option* add_out_option(CLI::App& command, std::string& out, const std::string& help) {
  return command.add_option("--out", out, help)->required();
}

CLI::Option* add_json_flag(CLI::App& command, bool& json, const std::string& help) {
  return command.add_flag("--json", json, help);
}

CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed, const std::string& help) {
  return command.add_option("--seed", seed, help)->capture_default_str();
}

CLI::Option* add_seed_option(CLI::App& command, std::optional<std::uint64_t>& seed,
                             const std::string& help) {
  return command.add_option("--seed", seed, help);
}

CLI::Option* add_threads_option(CLI::App& command) {
  return command
      .add_option_function<int>(
          "--threads", [](int threads) { set_thread_count(threads); },
          "Threads to compute on (0: every core); the results are the same for any number")
      ->check(CLI::Range(0, 1024));
}

}  // namespace graspscope::app
