// graspscope's side of bench/sample_grasps.sh: the antipodal sampler and the aligned crops on one
// depth image, timed in-process (one thread).
//   bench_sampler DEPTH.npy GRASPS REPEATS
// prints "grasps_per_s=G crops_per_s=C edges=E grasps=N".
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <opencv2/core.hpp>

#include "graspscope/core/npy.hpp"
#include "graspscope/core/random_stream.hpp"
#include "graspscope/sessions/antipodal_sampler.hpp"
#include "graspscope/sessions/grasp_crop.hpp"
#include "graspscope/sessions/gripper.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: bench_sampler DEPTH.npy GRASPS REPEATS\n");
    return 2;
  }
  try {
    cv::setNumThreads(1);
    using namespace graspscope;
    const NpyArray array = read_npy(argv[1]);
    cv::Mat depth(static_cast<int>(array.shape[0]), static_cast<int>(array.shape[1]), CV_32FC1);
    std::memcpy(depth.data, array.bytes.data(), array.bytes.size());
    const int grasps = std::atoi(argv[2]), repeats = std::atoi(argv[3]);
    const auto k = render::primesense_intrinsics();
    using clock = std::chrono::steady_clock;

    std::size_t sampled = 0, edges = 0;
    sessions::AntipodalSample last;
    const auto t0 = clock::now();
    for (int r = 0; r < repeats; ++r) {
      RandomStream random(static_cast<std::uint64_t>(r));
      last = sessions::sample_antipodal_grasps(depth, k, grasps, {},
                                               sessions::Gripper().max_opening, random);
      sampled += last.grasps.size();
      edges = last.diagnostics.edge_pixels;
    }
    const double sample_s = std::chrono::duration<double>(clock::now() - t0).count();

    std::size_t crops = 0;
    double checksum = 0;
    const auto t1 = clock::now();
    for (int r = 0; r < repeats * 20; ++r) {
      for (const auto& g : last.grasps) {
        checksum += sessions::crop_grasp(depth, g).depth.at<float>(16, 16);
        ++crops;
      }
    }
    const double crop_s = std::chrono::duration<double>(clock::now() - t1).count();
    std::printf("grasps_per_s=%.1f crops_per_s=%.1f edges=%zu grasps=%zu checksum=%.3f\n",
                sampled / sample_s, crops / crop_s, edges, last.grasps.size(), checksum);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_sampler: %s\n", e.what());
    return 1;
  }
  return 0;
}
