// Colour maps: published values of each map, every map and its reversed form byte for byte
// against Debian's matplotlib (cmap(t, bytes=True)) around the bin boundaries and at every
// entry, and the unknown-name error.
#include "graspscope/overlays/colormap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

std::string str(const Rgb& c) {
  std::ostringstream text;
  text << "(" << int{c.r} << ", " << int{c.g} << ", " << int{c.b} << ")";
  return text.str();
}

// "a,b,c"
template <typename T, typename Format>
std::string join(const std::vector<T>& items, Format format) {
  std::string joined;
  for (const T& item : items) {
    if (!joined.empty()) joined += ',';
    joined += format(item);
  }
  return joined;
}

void expect_rgb(const std::string& name, double t, const Rgb& expected) {
  const Rgb got = Colormap::named(name).at(t);
  EXPECT_TRUE(got.r == expected.r && got.g == expected.g && got.b == expected.b)
      << name << "(" << t << ") = " << str(got) << ", expected " << str(expected);
}

TEST(Colormap, NamesAreEveryMapAndItsReversedForm) {
  const std::vector<std::string> expected = {"gray",   "gray_r",   "viridis", "viridis_r",
                                             "magma",  "magma_r",  "turbo",   "turbo_r",
                                             "RdYlBu", "RdYlBu_r", "RdYlGn",  "RdYlGn_r"};
  EXPECT_EQ(Colormap::names(), expected);
  for (const std::string& name : Colormap::names()) EXPECT_EQ(Colormap::named(name).name(), name);
}

// Expected bytes are the published values v truncated as matplotlib's bytes=True does
// (uint8(v * 255)); t = 0.5 picks entry 128 (matplotlib's int(t * 256)).
// viridis, magma: the 256-entry tables of van der Walt and Smith (CC0), as in matplotlib's
//   _cm_listed.py; e.g. viridis[255] = (0.993248, 0.906157, 0.143936) -> (253, 231, 36): not the
//   rounded hex #fde725 (253, 231, 37) often quoted, since matplotlib truncates.
// turbo: Google's 256-entry table (Anton Mikhailov, 2019, Apache-2.0), e.g. turbo[128] =
//   (0.64362, 0.98999, 0.23356).
// RdYlBu, RdYlGn: ColorBrewer's 11-class diverging schemes (colorbrewer2.org); with 256 entries at
//   i / 255, the classes 0, 2, 4, 8 and 10 of 0..10 fall on entries 0, 51, 102, 204 and 255,
//   which t = 0, 0.2, 0.4, 0.8 and 1 pick.
TEST(Colormap, PublishedValues) {
  expect_rgb("viridis", 0.0, {68, 1, 84});     // (0.267004, 0.004874, 0.329415)
  expect_rgb("viridis", 0.5, {32, 144, 140});  // (0.127568, 0.566949, 0.550556)
  expect_rgb("viridis", 1.0, {253, 231, 36});  // (0.993248, 0.906157, 0.143936)
  expect_rgb("magma", 0.0, {0, 0, 3});         // (0.001462, 0.000466, 0.013866)
  expect_rgb("magma", 0.5, {182, 54, 121});    // (0.716387, 0.214982, 0.475290)
  expect_rgb("magma", 1.0, {251, 252, 191});   // (0.987053, 0.991438, 0.749504)
  expect_rgb("turbo", 0.0, {48, 18, 59});      // (0.18995, 0.07176, 0.23217)
  expect_rgb("turbo", 0.5, {164, 252, 59});    // (0.64362, 0.98999, 0.23356)
  expect_rgb("turbo", 1.0, {122, 4, 2});       // (0.47960, 0.01583, 0.01055)
  expect_rgb("RdYlBu", 0.0, {165, 0, 38});     // a50026
  expect_rgb("RdYlBu", 0.2, {244, 109, 67});   // f46d43
  expect_rgb("RdYlBu", 0.4, {254, 224, 144});  // fee090
  expect_rgb("RdYlBu", 0.8, {116, 173, 209});  // 74add1
  expect_rgb("RdYlBu", 1.0, {49, 54, 149});    // 313695
  expect_rgb("RdYlGn", 0.0, {165, 0, 38});     // a50026
  expect_rgb("RdYlGn", 0.4, {254, 224, 139});  // fee08b
  expect_rgb("RdYlGn", 0.8, {102, 189, 99});   // 66bd63
  expect_rgb("RdYlGn", 1.0, {0, 104, 55});     // 006837
  expect_rgb("gray", 0.0, {0, 0, 0});
  expect_rgb("gray", 1.0, {255, 255, 255});
  // The reversed forms start where the maps end.
  expect_rgb("viridis_r", 0.0, {253, 231, 36});
  expect_rgb("viridis_r", 1.0, {68, 1, 84});
  expect_rgb("magma_r", 0.0, {251, 252, 191});
  expect_rgb("turbo_r", 1.0, {48, 18, 59});
  expect_rgb("RdYlBu_r", 0.0, {49, 54, 149});
  expect_rgb("RdYlGn_r", 0.0, {0, 104, 55});
  expect_rgb("RdYlGn_r", 1.0, {165, 0, 38});
  expect_rgb("gray_r", 0.0, {255, 255, 255});
  expect_rgb("gray_r", 1.0, {0, 0, 0});
  // matplotlib interpolates ColorBrewer's e0f3f8 (class 6 of RdYlBu) in floats, lands just under
  // 248 / 255 in blue and truncates it to 247.
  expect_rgb("RdYlBu", 0.6, {224, 243, 247});
}

std::string exact(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", t);
  return text;
}

// Points around the bin boundaries k / 256 (just below, on, just above), matplotlib's own sample
// points k / 255, the ends, values outside [0, 1] (matplotlib's under/over colours are the end
// entries) and the middle of every one of the 256 bins.
std::vector<double> probe_points() {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> ts = {0.0, -0.0, 1.0, 0.5, 1.0 / 3.0, 2.0 / 3.0, 0.1, 0.9, 1e-17};
  ts.insert(ts.end(), {std::nextafter(0.0, 1.0), std::nextafter(1.0, 0.0)});
  ts.insert(ts.end(), {-0.25, 1.25, -1e300, 1e300, -inf, inf});
  for (int k : {1, 2, 51, 64, 100, 127, 128, 129, 153, 187, 204, 254, 255}) {
    const double on = k / 256.0;
    ts.insert(ts.end(), {std::nextafter(on, 0.0), on, std::nextafter(on, 1.0), k / 255.0});
  }
  for (int i = 0; i < 256; ++i) ts.push_back((i + 0.5) / 256.0);
  return ts;
}

TEST(Colormap, EveryMapMatchesMatplotlibBytes) {
  const std::vector<double> ts = probe_points();
  const std::string names = join(Colormap::names(), [](const std::string& n) { return n; });
  const std::string points = join(ts, exact);
  const auto r = testing::run_python(R"(
import sys
try:
    import matplotlib
    import numpy as np
except ImportError as error:
    sys.exit("matplotlib is not importable: %s" % error)
t = np.array([float(s) for s in sys.argv[2].split(",")])
for name in sys.argv[1].split(","):
    rgb = matplotlib.colormaps[name](t, bytes=True)[:, :3]
    print(name, " ".join(str(v) for v in rgb.ravel()))
)",
                                     names + " " + points);
  ASSERT_EQ(r.exit_code, 0) << "Debian's /usr/bin/python3 with matplotlib is the reference here; "
                               "run scripts/install-deps --test (it installs python3-matplotlib).\n"
                            << r.err;

  std::map<std::string, std::vector<int>> reference;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string name;
    fields >> name;
    std::vector<int>& bytes = reference[name];
    for (int v; fields >> v;) bytes.push_back(v);
  }
  for (const std::string& name : Colormap::names()) {
    ASSERT_EQ(reference[name].size(), 3 * ts.size()) << name << "\n" << r.out;
    const Colormap map = Colormap::named(name);
    int mismatches = 0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const Rgb got = map.at(ts[i]);
      const int* want = &reference[name][3 * i];
      if (got.r != want[0] || got.g != want[1] || got.b != want[2]) {
        ++mismatches;
        ADD_FAILURE() << name << "(" << exact(ts[i]) << ") = " << str(got) << ", matplotlib ("
                      << want[0] << ", " << want[1] << ", " << want[2] << ")";
      }
    }
    EXPECT_EQ(mismatches, 0) << name;
  }
}

TEST(Colormap, NanIsTakenAsZero) {
  for (const std::string& name : Colormap::names()) {
    const Colormap map = Colormap::named(name);
    const Rgb nan = map.at(std::numeric_limits<double>::quiet_NaN()), zero = map.at(0.0);
    EXPECT_TRUE(nan.r == zero.r && nan.g == zero.g && nan.b == zero.b) << name;
  }
}

TEST(Colormap, UnknownNameIsAnErrorListingTheNames) {
  for (const std::string bad : {"jet", "Viridis", "viridis_r_r", ""}) {
    try {
      Colormap::named(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const Error& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("unknown colour map '" + bad + "'"), std::string::npos) << message;
      for (const std::string& name : Colormap::names())
        EXPECT_NE(message.find(" " + name), std::string::npos) << name << " in: " << message;
    }
  }
}

}  // namespace
}  // namespace graspscope::overlays
