// Fuzz target: a bins file (bins --out), as audit and score read it.
#include "fuzz_support.hpp"
#include "graspscope/export/binning_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      graspscope::fuzz::scratch_file("bins.json", graspscope::fuzz::as_text(data, size));
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::exporting::read_metric_bins(path); });
  return 0;
}
