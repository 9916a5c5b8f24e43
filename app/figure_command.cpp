// graspscope figure KIND --in results.json --out FILE: redraws one figure of a session's output
// folder from its saved results, without recomputing anything.
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/export/dataset_figures.hpp"
#include "graspscope/export/qualities_figure.hpp"
#include "graspscope/export/saved_session.hpp"
#include "graspscope/export/session_figures.hpp"
#include "graspscope/overlays/colormap.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct FigureOptions {
  std::string kind;
  std::vector<std::string> inputs;
  std::vector<std::string> names;
  std::string out;
  exporting::FigureStyle style;
  bool range_fixed = false;  // --vmin or --vmax given
  bool json = false;
};

// --vmin, --vmax and --auto-range: one colour range of E, or an Error naming the option.
void check_range(const exporting::FigureStyle& style, bool fixed) {
  if (style.range.fit_to_data && fixed)
    throw Error("--auto-range fits the colour range to the data: give it or --vmin/--vmax");
  if (!(style.range.vmin < style.range.vmax))
    throw Error("--vmin/--vmax: the colour range of E needs vmin < vmax, got " +
                std::to_string(style.range.vmin) + " to " + std::to_string(style.range.vmax));
}

int run(const FigureOptions& o) {
  // The figure's file, and with --json a summary (extra: the kind's own keys).
  const auto report = [&o](nlohmann::json extra = nlohmann::json::object()) {
    if (!o.json) {
      std::cout << o.out << "\n";
      return 0;
    }
    nlohmann::json summary = {{"kind", o.kind}, {"out", o.out}};
    summary.update(extra);
    std::cout << summary.dump(2) << "\n";
    return 0;
  };
  // The audit's and the confusion's figures, from audit.json and metrics.json.
  if (const auto dataset = exporting::find_dataset_figure(o.kind)) {
    if (o.inputs.size() != 1)
      throw Error("--in: the " + o.kind + " figure draws one " +
                  (exporting::is_audit_figure(*dataset) ? "audit.json" : "metrics.json"));
    overlays::Colormap::named(o.style.colormap);  // an Error listing the names
    exporting::redraw_dataset_figure(*dataset, o.inputs.front(), o.style, o.out);
    return report();
  }
  const bool compare = o.kind == "compare";
  check_range(o.style, o.range_fixed);
  if (o.style.iteration && o.kind != "grasps")
    throw Error("--iteration: only the grasps figure draws one iteration (cem draws them all)");
  if (!compare && o.inputs.size() != 1)
    throw Error("--in: the " + o.kind + " figure draws one session; compare draws several");
  overlays::Colormap::named(o.style.colormap);  // an Error listing the names
  if (o.kind == "grasps" && exporting::is_qualities_file(o.inputs.front())) {
    if (o.style.iteration) throw Error("--iteration: a score's qualities.json has no iterations");
    exporting::write_qualities_figure(o.inputs.front(), o.style, o.out);
    return report();
  }
  if (o.kind == "sampling" && exporting::is_grasps_file(o.inputs.front())) {
    // A `sample` folder's grasps.json: its stages, free and colliding grasps apart.
    exporting::write_sample_figure(exporting::read_saved_sample(o.inputs.front()), o.style, o.out);
    return report();
  }
  std::vector<exporting::SavedSession> saved;
  for (const auto& in : o.inputs) saved.push_back(exporting::read_saved_session(in));
  const exporting::SavedSession& s = saved.front();
  const exporting::SessionFigureData data = exporting::session_figure_data(s);
  if (compare) {
    // Each session's run, and its second scorer's when it compared two.
    std::vector<const sessions::CemResult*> runs;
    std::vector<std::string> names;
    for (const auto& one : saved) {
      runs.push_back(&one.cem);
      names.push_back(one.scorer_name);
      if (one.comparison) {
        runs.push_back(&one.comparison->second);
        names.push_back(one.comparison->first);
      }
    }
    if (runs.size() < 2)
      throw Error(
          "--in: compare draws two runs or more: a session with a compare section, or "
          "--in given twice");
    if (!o.names.empty() && o.names.size() != runs.size())
      throw Error("--names: give one name per run (" + std::to_string(runs.size()) + ")");
    if (!o.names.empty()) names = o.names;
    exporting::write_comparison_figure(data, names, runs, o.style, o.out);
  } else {
    exporting::write_session_figure(exporting::parse_session_figure(o.kind), data, o.style, o.out);
  }
  if (o.kind == "section") return report({{"section", exporting::section_json(data, o.style)}});
  return report();
}

}  // namespace

void add_figure_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<FigureOptions>();
  CLI::App* cmd = app.add_subcommand(
      "figure",
      "Redraw one figure of a session from its saved results.json (as `run` and `demo` write "
      "it), without recomputing: grasps (the final candidates coloured by E), sampling (edges, "
      "normals, seeds), cem (the CEM snapshot grid), compare (the runs of the CEM side "
      "by side: a session's two scorers, or several sessions of one scene), heatmap (the grasp "
      "function, raw and smoothed), "
      "crops (the best candidates' aligned crops), seeds (the seeds coloured by their most "
      "likely class, Figure 5.3) or section (the raw and smoothed grasp function along one "
      "line of its grid). From an audit's audit.json: histogram (the "
      "metric with the threshold), edges (each binning method's edges), counts (grasps per "
      "class), samples (crops of each class, from the audited dataset); from a confusion's "
      "metrics.json: confusion (the matrices), differences (predicted - true bin). The "
      "output's extension picks PNG, SVG or PDF.");
  cmd->add_option("kind", o->kind,
                  "grasps, sampling, cem, compare, heatmap, crops, seeds, section, histogram, "
                  "edges, counts, samples, confusion or differences")
      ->required()
      ->check(CLI::IsMember({"grasps", "sampling", "cem", "compare", "heatmap", "crops", "seeds",
                             "section", "histogram", "edges", "counts", "samples", "confusion",
                             "differences"}));
  cmd->add_option("--in", o->inputs,
                  "A session's results.json (compare: one that compared scorers, or several; "
                  "grasps: also a score's qualities.json; sampling: also a `sample` folder's "
                  "grasps.json); an audit.json or metrics.json, or the folder holding it")
      ->required();
  add_out_option(*cmd, o->out, "The figure file: .png, .svg or .pdf");
  cmd->add_option("--names", o->names, "compare: a name per run (default: the scorers' names)")
      ->delimiter(',');
  add_figure_style_options(*cmd, o->style);
  auto& glyph = o->style.glyph;
  cmd->add_option("--line-width", glyph.line_width, "grasps: the glyphs' line width, points")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 20.0));
  cmd->add_option("--glyph-scale", glyph.scale, "grasps: the jaw bars' length, times the jaws'")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 10.0));
  cmd->add_flag("!--no-axis-line", glyph.axis_line, "grasps: no line between the jaws");
  cmd->add_flag("--center-markers", glyph.center_marker, "grasps: a dot at each grasp centre");
  cmd->add_flag("--class-labels", o->style.class_labels, "grasps: each grasp's class beside it");
  cmd->add_flag("--on-color", o->style.on_color,
                "grasps: on the colour image (color.png of the folder) instead of the depth");
  auto* vmin = cmd->add_option("--vmin", o->style.range.vmin,
                               "grasps, cem, compare: E at the colour map's first colour")
                   ->capture_default_str();
  auto* vmax = cmd->add_option("--vmax", o->style.range.vmax,
                               "grasps, cem, compare: E at the colour map's last colour")
                   ->capture_default_str();
  cmd->add_flag("--auto-range", o->style.range.fit_to_data,
                "grasps, cem, compare: the colour range fitted to the E drawn (the bar says so)");
  cmd->add_flag(
      "--ids", o->style.ids,
      "grasps, cem, compare: each grasp's id beside it (cem, compare: where it has room)");
  cmd->add_option_function<std::size_t>(
      "--iteration", [o](std::size_t k) { o->style.iteration = k; },
      "grasps: draw CEM iteration K's candidates (0: the seeds; default: the last)");
  auto* row = cmd->add_option("--row", o->style.section_row,
                              "section: the grasp function's grid row to cut along (default: "
                              "the row through the smoothed peak)")
                  ->check(CLI::NonNegativeNumber);
  cmd->add_option("--column", o->style.section_column,
                  "section: cut along this grid column instead of a row")
      ->check(CLI::NonNegativeNumber)
      ->excludes(row);
  add_json_flag(
      *cmd, o->json,
      "Print a summary as JSON (section: the cells drawn, with their raw and smoothed E)");
  cmd->callback([o, vmin, vmax, &action] {
    o->range_fixed = vmin->count() > 0 || vmax->count() > 0;
    action = [o] { return run(*o); };
  });
}

}  // namespace graspscope::app
