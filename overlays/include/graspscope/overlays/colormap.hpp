// Colour maps as lookup tables from [0, 1] to RGB, and the categorical palette of object ids.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace graspscope::overlays {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class Colormap {
 public:
  // "gray" (black -> white) or "gray_r" (white -> black, the default for depth: near is light).
  static Colormap named(const std::string& name);
  Rgb at(double t) const;  // t clamped to [0, 1]
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::array<Rgb, 256> table_{};
};

// The colour drawn where depth has no return (0 or NaN), named in every depth legend.
constexpr Rgb kNoReturnColor{214, 96, 77};

// Distinguishable colours for segmentation ids; id 0 (table, background) is black.
Rgb id_color(std::uint16_t id);

}  // namespace graspscope::overlays
