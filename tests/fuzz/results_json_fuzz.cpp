// Fuzz target: results.json as figure reads it, beside the files a tiny session's run wrote
// (results_json/companions: its depth, colour, sampler edges and grasp-function grids).
#include <filesystem>

#include "fuzz_support.hpp"
#include "graspscope/export/saved_session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const auto path =
      graspscope::fuzz::scratch_file("results.json", graspscope::fuzz::as_text(data, size));
  static const bool copied = [&] {
    for (const auto& entry :
         fs::directory_iterator(fs::path(GRASPSCOPE_FUZZ_DIR) / "results_json" / "companions"))
      fs::copy_file(entry.path(), path.parent_path() / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
    return true;
  }();
  (void)copied;
  graspscope::fuzz::refuse_only_with_error(
      [&] { graspscope::exporting::read_saved_session(path); });
  return 0;
}
