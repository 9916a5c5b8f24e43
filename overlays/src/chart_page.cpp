#include <algorithm>
#include <vector>

#include "chart.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {
namespace {

constexpr double kSpare = 4;  // points: margins settle a little differently at another size

}  // namespace

PageSize stacked_min_page(std::span<Axes* const> panels, double gap_pt,
                          std::span<const double> weights) {
  GS_CHECK(weights.empty() || weights.size() == panels.size(), "one weight per panel");
  std::vector<double> w(panels.size(), 1.0);
  if (!weights.empty()) w.assign(weights.begin(), weights.end());
  double total = 0;
  for (double x : w) total += x;
  PageSize least{0, gap_pt * (panels.size() - 1.0)};
  double plots = 0;  // the plots' heights together, each panel's share holding its own minimum
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const Margins m = panels[i]->required_margins();
    const auto [plot_w, plot_h] = panels[i]->min_plot_size();
    least.width_pt = std::max(least.width_pt, m.left + m.right + plot_w + kSpare);
    least.height_pt += m.top + m.bottom + kSpare;
    plots = std::max(plots, plot_h * total / w[i]);
  }
  least.height_pt += plots;
  return least;
}

ChartPage fit_chart_page(std::span<const double> size, ChartPage own, PageSize least, double dpi) {
  if (size.empty()) return own;
  const double aspect =
      size.size() == 2 && size[0] > 0 ? size[1] / size[0] : own.height_in / own.width_in;
  const auto page = [&](double width_in) {
    return PageSize{std::max(width_in * kPointsPerInch, least.width_pt),
                    std::max(width_in * aspect * kPointsPerInch, least.height_pt)};
  };
  const double width_in = fit_to_size(page, own.width_in, size, dpi);
  const PageSize fitted = page(width_in);
  return {fitted.width_pt / kPointsPerInch, fitted.height_pt / kPointsPerInch};
}

void write_single_chart(const std::filesystem::path& out, ChartPage own,
                        std::span<const double> size, double dpi,
                        const std::function<Axes(Canvas&)>& build) {
  ChartPage page = own;
  if (!size.empty()) {
    Canvas probe("probe.svg", own.width_in, own.height_in);  // measured on, never saved
    Axes axes = build(probe);
    Axes* const stack[] = {&axes};
    page = fit_chart_page(size, own, stacked_min_page(stack, 0), dpi);
  }
  Canvas canvas(out, page.width_in, page.height_in, dpi);
  build(canvas).draw();
  canvas.save();
}

}  // namespace graspscope::overlays
