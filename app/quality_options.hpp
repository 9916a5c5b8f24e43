// The Ferrari-Canny and perturbation options that `epsilon` and `score` share.
#pragma once

#include <CLI/CLI.hpp>

#include "graspscope/sessions/ferrari_canny.hpp"
#include "graspscope/sessions/robust_epsilon.hpp"

namespace graspscope::app {

void add_metric_options(CLI::App& command, sessions::FerrariCannyParams& params);
// samples_flag names the option that sets the number of perturbations ("--robust", "--samples").
void add_uncertainty_options(CLI::App& command, sessions::PoseUncertainty& uncertainty,
                             const std::string& samples_flag, const std::string& samples_help);

}  // namespace graspscope::app
