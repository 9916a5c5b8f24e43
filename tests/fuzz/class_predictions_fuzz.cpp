// Fuzz target: the confusion command's predictions file against a fixed truth file.
#include "fuzz_support.hpp"
#include "graspscope/export/class_predictions_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"predictions.csv", "predictions.npy", "predictions.txt"};
  static const auto truth = graspscope::fuzz::scratch_file("truth.txt", "0\n1\n2\n1\n");
  const auto path = graspscope::fuzz::scratch_file_named(kNames, data, size);
  graspscope::fuzz::refuse_only_with_error(
      [&] { graspscope::exporting::read_class_predictions(truth, path, std::nullopt); });
  graspscope::fuzz::refuse_only_with_error(
      [&] { graspscope::exporting::read_class_predictions(path, truth, 3); });
  return 0;
}
