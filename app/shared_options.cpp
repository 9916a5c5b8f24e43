#include "shared_options.hpp"

#include <charconv>

#include "graspscope/core/parallel.hpp"

namespace graspscope::app {

CLI::Validator non_empty_path() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "an empty path (it would write into the current folder)" : "";
      },
      "");
}

CLI::Option* add_out_option(CLI::App& command, std::string& out, const std::string& help) {
  return command.add_option("--out", out, help)->required()->check(non_empty_path());
}

CLI::Option* add_json_flag(CLI::App& command, bool& json, const std::string& help) {
  return command.add_flag("--json", json, help);
}

namespace {

// A whole number in 0 .. 2^64 - 1, exactly: CLI11 would take 2^64 as 2^64 - 1.
CLI::Validator seed_range() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc() || end != text.data() + text.size())
          return "expected a whole number in 0 .. 18446744073709551615, got " + text;
        return "";
      },
      "");
}

}  // namespace

CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed, const std::string& help) {
  return command.add_option("--seed", seed, help)->capture_default_str()->check(seed_range());
}

CLI::Option* add_seed_option(CLI::App& command, std::optional<std::uint64_t>& seed,
                             const std::string& help) {
  return command.add_option("--seed", seed, help)->check(seed_range());
}

CLI::Option* add_threads_option(CLI::App& command) {
  return command
      .add_option_function<int>(
          "--threads", [](int threads) { set_thread_count(threads); },
          "Threads to compute on (0: every core); the results are the same for any number")
      ->check(CLI::Range(0, 1024));
}

CLI::Option* add_shard_option(CLI::App& command, std::optional<Shard>& shard,
                              const std::string& help) {
  return command
      .add_option_function<std::string>(
          "--shard", [&shard](const std::string& text) { shard = parse_shard(text, "--shard"); },
          help)
      ->type_name("I/N");
}

}  // namespace graspscope::app
