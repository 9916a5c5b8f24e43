// Exact Jenks in-process on one core, for bench/jenks.sh: a metric .npy (float32 or float64)
// sorted (sort_values), its ties collapsed and partitioned into K classes, timed apart from reading
// the file.
//   bench_jenks METRIC.npy CLASSES
// prints "sort_s=... collapse_s=... jenks_s=... total_s=... wss=... values=...".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "graspscope/core/npy.hpp"
#include "jenks.hpp"

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_jenks METRIC.npy CLASSES\n");
    return 2;
  }
  std::vector<double> x = graspscope::npy_as_doubles(graspscope::read_npy(argv[1]));
  std::erase_if(x, [](double v) { return !std::isfinite(v) || v == 0.0; });
  const int classes = std::atoi(argv[2]);
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const auto t0 = Clock::now();
  graspscope::sessions::sort_values(x);
  const auto t1 = Clock::now();
  const graspscope::sessions::WeightedValues v = graspscope::sessions::collapse_sorted(x);
  const auto t2 = Clock::now();
  const graspscope::sessions::JenksPartition p = graspscope::sessions::exact_jenks(v, classes);
  const auto t3 = Clock::now();
  std::printf("sort_s=%.3f collapse_s=%.3f jenks_s=%.3f total_s=%.3f wss=%.10g values=%zu\n",
              seconds(t0, t1), seconds(t1, t2), seconds(t2, t3), seconds(t0, t3), p.within_ss,
              x.size());
  return 0;
}
