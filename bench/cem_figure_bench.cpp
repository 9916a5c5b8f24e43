// The CEM snapshot grid in-process, for bench/cem_figure.sh: the depth image and the candidates
// from .npy files (as bench/cem_figure_matplotlib.py reads them), the figure written as PNG
// `repeats` times (layout, drawing, PNG encoding and the atomic write), each write timed.
//   bench_cem_figure DEPTH.npy GRASPS.npy OUT.png REPEATS
// DEPTH: H x W float32 metres; GRASPS: N x 9 float64 rows [iteration, centre x, centre y, angle,
// depth, width, E, elite, outlier], iterations from 0 in order; the best grasp is the last
// iteration's highest E. Prints "median_s=... min_s=... repeats=... grasps=... panels=...
// width_in=... height_in=... crop=x,y,w,h" (the figure's size and the image region its panels
// show, for the peer to draw the same).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "graspscope/core/npy.hpp"
#include "graspscope/overlays/cem_figure.hpp"
#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/sessions/cem.hpp"

namespace gs = graspscope;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: bench_cem_figure DEPTH.npy GRASPS.npy OUT.png REPEATS\n");
    return 2;
  }
  const gs::NpyArray depth_npy = gs::read_npy(argv[1]);
  const std::vector<double> depth_values = gs::npy_as_doubles(depth_npy);
  cv::Mat depth(static_cast<int>(depth_npy.shape.at(0)), static_cast<int>(depth_npy.shape.at(1)),
                CV_32FC1);
  for (int i = 0; i < depth.rows * depth.cols; ++i)
    depth.at<float>(i / depth.cols, i % depth.cols) = static_cast<float>(depth_values[i]);

  const gs::NpyArray grasps_npy = gs::read_npy(argv[2]);
  const std::vector<double> rows = gs::npy_as_doubles(grasps_npy);
  gs::sessions::CemResult cem;
  for (std::size_t i = 0; i + 9 <= rows.size(); i += 9) {
    const std::size_t iteration = static_cast<std::size_t>(rows[i]);
    while (cem.iterations.size() <= iteration) {
      cem.iterations.emplace_back();
      cem.iterations.back().index = static_cast<int>(cem.iterations.size()) - 1;
    }
    gs::sessions::CemCandidate c;
    c.id = i / 9;
    c.grasp.center = {rows[i + 1], rows[i + 2]};
    c.grasp.angle = rows[i + 3];
    c.grasp.depth = rows[i + 4];
    c.grasp.width = rows[i + 5];
    c.quality.expected = rows[i + 6];
    c.elite = rows[i + 7] != 0;
    c.outlier = rows[i + 8] != 0;
    cem.iterations[iteration].candidates.push_back(c);
  }
  const auto& last = cem.iterations.back().candidates;
  cem.best_iteration = cem.iterations.size() - 1;
  cem.best_index =
      static_cast<std::size_t>(std::max_element(last.begin(), last.end(),
                                                [](const auto& a, const auto& b) {
                                                  return a.quality.expected < b.quality.expected;
                                                }) -
                               last.begin());

  const int repeats = std::max(1, std::atoi(argv[4]));
  std::vector<double> seconds;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    gs::overlays::write_cem_figure(depth, cem, gs::render::primesense_intrinsics(), {}, {},
                                   argv[3]);
    seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::sort(seconds.begin(), seconds.end());
  const double median =
      repeats % 2 ? seconds[repeats / 2] : (seconds[repeats / 2 - 1] + seconds[repeats / 2]) / 2;
  const gs::overlays::CemFigureLayout layout =
      gs::overlays::cem_figure_layout(depth, cem, gs::render::primesense_intrinsics(), {}, {});
  std::printf(
      "median_s=%.4f min_s=%.4f repeats=%d grasps=%zu panels=%zu width_in=%.4f height_in=%.4f "
      "crop=%d,%d,%d,%d\n",
      median, seconds.front(), repeats, rows.size() / 9, cem.iterations.size(),
      layout.width_pt / 72, layout.height_pt / 72, layout.crop.x, layout.crop.y, layout.crop.width,
      layout.crop.height);
  return 0;
}
