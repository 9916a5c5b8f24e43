// Fuzz target: the numeric CSV and whitespace-separated TXT readers (values and tables).
#include "fuzz_support.hpp"
#include "graspscope/core/numeric_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"fuzz.csv", "fuzz.txt", "fuzz.CSV", "fuzz"};
  const auto path = graspscope::fuzz::scratch_file_named(kNames, data, size);
  const std::string key = size > 0 && (data[0] & 4) != 0 ? "1" : "";
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::read_numeric_values(path, key); });
  graspscope::fuzz::refuse_only_with_error([&] { graspscope::read_numeric_table(path, key); });
  return 0;
}
