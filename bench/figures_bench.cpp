// Every session figure kind in-process, for bench/figures.sh: the saved session read once
// (read_saved_session, as `graspscope figure` reads it), then one kind written as PNG `writes`
// times at a paper's size through the writer `figure` uses (layout, drawing, PNG encoding, the
// atomic write), each write timed.
//   bench_figures RESULTS.json KIND OUT.png WIDTH_IN FONT_PT DPI WRITES
// KIND: grasps, sampling, cem, heatmap, crops or compare (the session's two scorers). Prints
// "median_s=... min_s=... writes=...".
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "graspscope/export/saved_session.hpp"
#include "graspscope/export/session_figures.hpp"

namespace gs = graspscope;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr,
                 "usage: bench_figures RESULTS.json KIND OUT.png WIDTH_IN FONT_PT DPI WRITES\n");
    return 2;
  }
  const gs::exporting::SavedSession saved = gs::exporting::read_saved_session(argv[1]);
  const gs::exporting::SessionFigureData data = gs::exporting::session_figure_data(saved);
  const std::string kind = argv[2];
  gs::exporting::FigureStyle style;
  style.size = {std::atof(argv[4])};
  style.font_pt = std::atof(argv[5]);
  style.dpi = std::atof(argv[6]);
  const int writes = std::atoi(argv[7]);
  std::vector<double> seconds;
  for (int i = 0; i < writes; ++i) {
    const Clock::time_point start = Clock::now();
    if (kind == "compare") {
      gs::exporting::write_comparison_figure(data, {saved.scorer_name, saved.comparison->first},
                                             {&saved.cem, &saved.comparison->second}, style,
                                             argv[3]);
    } else {
      gs::exporting::write_session_figure(gs::exporting::parse_session_figure(kind), data, style,
                                          argv[3]);
    }
    seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("median_s=%.5f min_s=%.5f writes=%d\n", seconds[seconds.size() / 2], seconds.front(),
              writes);
  return 0;
}
