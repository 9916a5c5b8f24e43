// Every figure kind of `graspscope figure` in-process, for bench/figures.sh: its input read once
// as `figure` reads it, then one kind written as PNG `writes` times at a paper's size through the
// writer `figure` calls (layout, drawing, PNG encoding, the atomic write), each write timed.
//   bench_figures IN KIND OUT.png WIDTH_IN FONT_PT DPI WRITES
// IN picks the writer as `figure` does: a session's results.json (KIND grasps, sampling, cem,
// compare (the session's two scorers), heatmap, crops, seeds or section), a `sample` folder's
// grasps.json (sampling), a `score` folder's qualities.json (grasps: write_qualities_figure
// reads qualities.json, grasps.json and depth.npy in each write, the only way it is called), an
// audit.json (histogram, edges, counts, samples: the class samples' crops read from the dataset
// once) or a confusion's metrics.json (confusion, differences). Prints "median_s=... min_s=...
// writes=...".
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/core/json_file.hpp"
#include "graspscope/export/dataset_figures.hpp"
#include "graspscope/export/qualities_figure.hpp"
#include "graspscope/export/saved_sample.hpp"
#include "graspscope/export/saved_session.hpp"
#include "graspscope/export/session_figures.hpp"

namespace gs = graspscope;
namespace ex = graspscope::exporting;
using Clock = std::chrono::steady_clock;

namespace {

// Times writes calls of write and prints their median and minimum.
void time_writes(int writes, const std::function<void()>& write) {
  std::vector<double> seconds;
  for (int i = 0; i < writes; ++i) {
    const Clock::time_point start = Clock::now();
    write();
    seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("median_s=%.5f min_s=%.5f writes=%d\n", seconds[seconds.size() / 2], seconds.front(),
              writes);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr, "usage: bench_figures IN KIND OUT.png WIDTH_IN FONT_PT DPI WRITES\n");
    return 2;
  }
  const std::string in = argv[1];
  const std::string kind = argv[2];
  const std::string out = argv[3];
  ex::FigureStyle style;
  style.size = {std::atof(argv[4])};
  style.font_pt = std::atof(argv[5]);
  style.dpi = std::atof(argv[6]);
  const int writes = std::atoi(argv[7]);
  if (const std::optional<ex::DatasetFigure> dataset = ex::find_dataset_figure(kind)) {
    const nlohmann::json saved = gs::read_json_file(in);
    ex::ClassSampleImages images;
    if (*dataset == ex::DatasetFigure::kSamples) images = ex::read_class_sample_images(saved, in);
    time_writes(writes,
                [&] { ex::write_dataset_figure(*dataset, saved, in, style, out, &images); });
  } else if (kind == "grasps" && ex::is_qualities_file(in)) {
    time_writes(writes, [&] { ex::write_qualities_figure(in, style, out); });
  } else if (kind == "sampling" && ex::is_grasps_file(in)) {
    const ex::SavedSample sample = ex::read_saved_sample(in);
    time_writes(writes, [&] { ex::write_sample_figure(sample, style, out); });
  } else {
    const ex::SavedSession saved = ex::read_saved_session(in);
    const ex::SessionFigureData data = ex::session_figure_data(saved);
    if (kind == "compare") {
      time_writes(writes, [&] {
        ex::write_comparison_figure(data, {saved.scorer_name, saved.comparison->first},
                                    {&saved.cem, &saved.comparison->second}, style, out);
      });
    } else {
      const ex::SessionFigure figure = ex::parse_session_figure(kind);
      time_writes(writes, [&] { ex::write_session_figure(figure, data, style, out); });
    }
  }
  return 0;
}
