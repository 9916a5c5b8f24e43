#include "graspscope/overlays/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

namespace {

struct NamedTable {
  std::string_view name;
  const std::array<Rgb, 256>* table;
};

// The tables, generated from matplotlib by scripts/gen-colormap-tables.
#include "colormap_tables.inc"

}  // namespace

Colormap Colormap::named(const std::string& name) {
  for (const NamedTable& entry : kNamedTables) {
    if (entry.name == name) {
      Colormap map;
      map.name_ = name;
      map.table_ = *entry.table;
      return map;
    }
  }
  std::string expected;
  for (const std::string& known : names()) expected += (expected.empty() ? "" : ", ") + known;
  throw Error("unknown colour map '" + name + "' (expected one of " + expected + ")");
}

std::vector<std::string> Colormap::names() {
  std::vector<std::string> all;
  for (const NamedTable& entry : kNamedTables) all.emplace_back(entry.name);
  return all;
}

Rgb Colormap::at(double t) const {
  if (std::isnan(t)) t = 0.0;
  // matplotlib: int(t * N) for N = 256 entries, t == 1 mapped to the last entry.
  const int index = std::min(static_cast<int>(std::clamp(t, 0.0, 1.0) * 256.0), 255);
  return table_[index];
}

Rgb tab10(std::size_t index) {
  static constexpr std::array<Rgb, 10> kColors{{{31, 119, 180},
                                                {255, 127, 14},
                                                {44, 160, 44},
                                                {214, 39, 40},
                                                {148, 103, 189},
                                                {140, 86, 75},
                                                {227, 119, 194},
                                                {127, 127, 127},
                                                {188, 189, 34},
                                                {23, 190, 207}}};
  return kColors[index % kColors.size()];
}

Rgb id_color(std::uint16_t id) {
  if (id == 0) return {0, 0, 0};
  return tab10(id - 1u);
}

}  // namespace graspscope::overlays
