// Fuzz target: a predictions file (.csv or .npy) matched to grasp ids, as score reads it.
#include "fuzz_support.hpp"
#include "predictions_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"predictions.csv", "predictions.npy"};
  const auto path = graspscope::fuzz::scratch_file_named(kNames, data, size);
  const auto outputs = size > 0 && (data[0] & 2) != 0
                           ? graspscope::sessions::ModelOutputs::kLogits
                           : graspscope::sessions::ModelOutputs::kProbabilities;
  graspscope::fuzz::refuse_only_with_error([&] {
    graspscope::sessions::read_predictions(path, {0, 1, 2}, outputs);
  });
  return 0;
}
