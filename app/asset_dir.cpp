#include "asset_dir.hpp"

#include "graspscope/core/error.hpp"

namespace graspscope::app {

std::filesystem::path asset_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "graspscope" / "assets";
    if (std::filesystem::is_directory(installed)) return installed;
  }
  const std::filesystem::path source = GRASPSCOPE_ASSET_DIR;
  if (std::filesystem::is_directory(source)) return source;
  throw Error("cannot find graspscope's assets (looked beside the executable and in " +
              source.string() + ")");
}

}  // namespace graspscope::app
