// The options every subcommand shares, declared once (DESIGN.md's CLI contract): --out DIR where
// it writes, --json for a machine-readable summary on stdout, --seed N where anything is random,
// --threads N where work runs on all cores, --shard I/N where a job runs in parts.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

#include "graspscope/core/shard.hpp"
#include "graspscope/export/figure_style.hpp"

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

// --shard I/N: do only part I of N contiguous, balanced parts of the command's items
// (graspscope/core/shard.hpp; a Slurm array task's $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT),
// set when the option is parsed; absent: all of them. help says what the items are.
CLI::Option* add_shard_option(CLI::App& command, std::optional<Shard>& shard,
                              const std::string& help);

// The options of every figure: --size column|text|W|W,H (inches), --font-size PT, --dpi and
// --cmap, into style. A size without --font-size sets the paper's smallest text
// (overlays::kPaperFontPt).
void add_figure_style_options(CLI::App& command, exporting::FigureStyle& style);

}  // namespace graspscope::app
