// What `run` and `demo` share: run a session into an output folder and report where it went.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "graspscope/sessions/session_spec.hpp"

namespace graspscope::app {

// Runs spec (its seed replaced by `seed` when given) into out; prints the report's path, or a
// JSON summary with `json`. Returns the exit code. Unless `force`, a session whose estimated
// memory exceeds 16 GiB is refused first (Error with the estimate).
int run_session_folder(sessions::SessionSpec spec, std::optional<std::uint64_t> seed,
                       const std::string& out, bool json, bool force, const std::string& subcommand,
                       const nlohmann::json& options);

}  // namespace graspscope::app
