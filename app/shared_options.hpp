// The options every subcommand shares, declared once (DESIGN.md's CLI contract): --out DIR where
// it writes, --json for a machine-readable summary on stdout, --seed N where anything is random,
// --threads N where work runs on all cores.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

namespace graspscope::app {

// Refuses "": an output path that is empty would write into the current folder.
CLI::Validator non_empty_path();
// Required, not empty; a caller whose --out is optional or a file says so through the returned
// option.
CLI::Option* add_out_option(CLI::App& command, std::string& out,
                            const std::string& help = "Output folder (created if missing)");
CLI::Option* add_json_flag(CLI::App& command, bool& json,
                           const std::string& help = "Print a machine-readable summary on stdout");
// help says what the seed draws ("Seed of the sampler").
CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed, const std::string& help);
// A seed that overrides another (a session file's) only when given.
CLI::Option* add_seed_option(CLI::App& command, std::optional<std::uint64_t>& seed,
                             const std::string& help);

// --threads N: the size of the process's thread pool (graspscope/core/parallel.hpp), set when
// the option is parsed; 0 or absent: every core. Results do not depend on it.
CLI::Option* add_threads_option(CLI::App& command);

}  // namespace graspscope::app
