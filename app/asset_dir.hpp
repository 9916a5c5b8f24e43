// Where the project's assets are: beside an installed executable (../share/graspscope/assets),
// else the source tree the executable was built from.
#pragma once

#include <filesystem>

namespace graspscope::app {

std::filesystem::path asset_dir();

}  // namespace graspscope::app
