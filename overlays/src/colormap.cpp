#include "graspscope/overlays/colormap.hpp"

#include <algorithm>
#include <cmath>

#include "graspscope/core/error.hpp"

namespace graspscope::overlays {

Colormap Colormap::named(const std::string& name) {
  Colormap map;
  map.name_ = name;
  if (name == "gray" || name == "gray_r") {
    for (int i = 0; i < 256; ++i) {
      const auto v = static_cast<std::uint8_t>(name == "gray" ? i : 255 - i);
      map.table_[i] = {v, v, v};
    }
    return map;
  }
  throw Error("unknown colour map '" + name + "' (expected gray or gray_r)");
}

Rgb Colormap::at(double t) const {
  if (!std::isfinite(t)) t = 0.0;
  const int index = static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0));
  return table_[index];
}

Rgb id_color(std::uint16_t id) {
  if (id == 0) return {0, 0, 0};
  // Tableau-like qualitative palette, repeated for ids beyond its length.
  static constexpr std::array<Rgb, 10> palette = {{{31, 119, 180},
                                                   {255, 127, 14},
                                                   {44, 160, 44},
                                                   {214, 39, 40},
                                                   {148, 103, 189},
                                                   {140, 86, 75},
                                                   {227, 119, 194},
                                                   {127, 127, 127},
                                                   {188, 189, 34},
                                                   {23, 190, 207}}};
  return palette[(id - 1u) % palette.size()];
}

}  // namespace graspscope::overlays
