#include "shared_options.hpp"

#include <charconv>
#include <cmath>

#include "graspscope/core/parallel.hpp"
#include "graspscope/overlays/figure_size.hpp"

namespace graspscope::app {

CLI::Validator non_empty_path() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "an empty path (it would write into the current folder)" : "";
      },
      "");
}

CLI::Option* add_out_option(CLI::App& command, std::string& out, const std::string& help) {
  return command.add_option("--out", out, help)->required()->check(non_empty_path());
}

CLI::Option* add_json_flag(CLI::App& command, bool& json, const std::string& help) {
  return command.add_flag("--json", json, help);
}

namespace {

// A whole number in 0 .. 2^64 - 1, exactly: CLI11 would take 2^64 as 2^64 - 1.
CLI::Validator seed_range() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (error != std::errc() || end != text.data() + text.size())
          return "expected a whole number in 0 .. 18446744073709551615, got " + text;
        return "";
      },
      "");
}

// "column", "text" or inches (1 to 100) for the width; inches for the height.
std::string parse_figure_size(const std::string& text, std::vector<double>& size) {
  size.clear();
  std::size_t start = 0;
  while (start <= text.size() && size.size() < 3) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string part = text.substr(start, comma - start);
    if (size.empty() && part == "column") {
      size.push_back(overlays::kColumnWidthIn);
    } else if (size.empty() && part == "text") {
      size.push_back(overlays::kTextWidthIn);
    } else {
      double inches = 0;
      const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), inches);
      if (part.empty() || error != std::errc() || end != part.data() + part.size())
        return "expected column, text, W or W,H in inches, got '" + text + "'";
      if (!(std::isfinite(inches) && inches >= 1 && inches <= 100))
        return "each side is 1 to 100 inches, got " + part;
      size.push_back(inches);
    }
    start = comma + 1;
  }
  if (size.size() > 2) return "expected column, text, W or W,H in inches, got '" + text + "'";
  return "";
}

}  // namespace

void add_figure_style_options(CLI::App& command, exporting::FigureStyle& style) {
  auto* font = command
                   .add_option("--font-size", style.font_pt,
                               "The smallest text, points (6 to 24; default: 7 with --size, "
                               "the figure's own sizes without)")
                   ->check(CLI::Range(6.0, 24.0));
  command
      .add_option_function<std::string>(
          "--size",
          [&style, font](const std::string& text) {
            const std::string problem = parse_figure_size(text, style.size);
            if (!problem.empty()) throw CLI::ValidationError("--size", problem);
            if (font->count() == 0) style.font_pt = overlays::kPaperFontPt;
          },
          "column (3.5 in wide), text (7 in), W or W,H in inches (1 to 100): the figure as wide "
          "as W, narrower where it would be taller than H (default: the figure's own size)")
      ->type_name("SIZE");
  command.add_option("--dpi", style.dpi, "Dots per inch of a PNG")
      ->capture_default_str()
      ->check(CLI::Range(30.0, 1200.0));
  command.add_option("--cmap", style.colormap, "Colour map of expected quality")
      ->capture_default_str();
}

CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed, const std::string& help) {
  return command.add_option("--seed", seed, help)->capture_default_str()->check(seed_range());
}

CLI::Option* add_seed_option(CLI::App& command, std::optional<std::uint64_t>& seed,
                             const std::string& help) {
  return command.add_option("--seed", seed, help)->check(seed_range());
}

CLI::Option* add_threads_option(CLI::App& command) {
  return command
      .add_option_function<int>(
          "--threads", [](int threads) { set_thread_count(threads); },
          "Threads to compute on (0: every core); the results are the same for any number")
      ->check(CLI::Range(0, 1024));
}

CLI::Option* add_shard_option(CLI::App& command, std::optional<Shard>& shard,
                              const std::string& help) {
  return command
      .add_option_function<std::string>(
          "--shard", [&shard](const std::string& text) { shard = parse_shard(text, "--shard"); },
          help)
      ->type_name("I/N");
}

}  // namespace graspscope::app
