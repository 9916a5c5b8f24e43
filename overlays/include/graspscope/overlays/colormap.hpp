// Colour maps as lookup tables from [0, 1] to RGB, byte for byte matplotlib's maps of the same
// names, and the categorical palette of object ids.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

class GRASPSCOPE_OVERLAYS_API Colormap {
 public:
  // One of names(): gray, viridis, magma, turbo, RdYlBu, RdYlGn and each reversed with the suffix
  // _r. viridis is the default for grasp qualities; gray_r for depth (near is light). Any other
  // name throws graspscope::Error listing names().
  static Colormap named(const std::string& name);
  // Every name named() accepts, each map followed by its reversed form.
  static std::vector<std::string> names();

  // The entry matplotlib's cmap(t, bytes=True) gives: index floor(t * 256), with t = 1 taking the
  // last of the 256 entries. t outside [0, 1] (infinities included) is clamped, as matplotlib's
  // default under/over colours are the end entries; NaN is taken as 0.
  Rgb at(double t) const;
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::array<Rgb, 256> table_{};
};

// The colour drawn where depth has no return (0 or NaN), named in every depth legend.
constexpr Rgb kNoReturnColor{214, 96, 77};

// matplotlib's tab10 colours (C0 blue, C1 orange, C2 green, ...); the index wraps around.
GRASPSCOPE_OVERLAYS_API Rgb tab10(std::size_t index);

// Distinguishable colours for segmentation ids: tab10 from id 1; id 0 (table, background) is
// black.
GRASPSCOPE_OVERLAYS_API Rgb id_color(std::uint16_t id);

}  // namespace graspscope::overlays
