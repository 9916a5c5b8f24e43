// Fitting figures to a size: every figure kind sized by a knob is drawn at exactly the page its
// layout measures, the search fits the width (or the height) asked and writes no file of its own,
// and sizes that are bad or too small are errors naming the size.
#include "graspscope/overlays/figure_size.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "graspscope/core/error.hpp"
#include "graspscope/overlays/canvas.hpp"
#include "graspscope/overlays/cem_figure.hpp"
#include "graspscope/overlays/crop_montage.hpp"
#include "graspscope/overlays/grasp_function_figure.hpp"
#include "graspscope/overlays/quality_figure.hpp"
#include "graspscope/overlays/sampling_figure.hpp"
#include "test_support.hpp"

namespace graspscope::overlays {
namespace {

namespace fs = std::filesystem;

const render::CameraIntrinsics kCamera = render::primesense_intrinsics();
const sessions::Gripper kGripper;
constexpr double kDpi = 100;

// A table at 0.7 m with a 60 x 60 px box at 0.66 m from (130, 90) and a patch without returns.
cv::Mat scene() {
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.7));
  depth(cv::Rect(130, 90, 60, 60)) = 0.66;
  depth(cv::Rect(200, 160, 8, 8)) = 0.0f;
  return depth;
}

sessions::Grasp2D grasp(double x, double y, double angle) {
  sessions::Grasp2D g;
  g.center = {x, y};
  g.angle = angle;
  g.depth = 0.68;
  return g;
}

sessions::CemResult cem_run() {
  sessions::CemResult cem;
  cem.iterations.resize(3);
  for (std::size_t i = 0; i < cem.iterations.size(); ++i) {
    cem.iterations[i].index = static_cast<int>(i);
    for (int j = 0; j < 4; ++j) {
      sessions::CemCandidate c;
      c.id = i * 4 + j;
      c.grasp = grasp(140 + 10 * j, 100 + 10 * i, 0.3 * j);
      c.quality.expected = 0.2 * j;
      c.elite = j == 3;
      cem.iterations[i].candidates.push_back(c);
    }
  }
  cem.best_iteration = 2;
  cem.best_index = 3;
  return cem;
}

sessions::AntipodalSample sample() {
  sessions::AntipodalSample s;
  for (int t = 130; t < 190; t += 2) {
    s.edges.push_back({{t, 90}, {0, -1}});
    s.edges.push_back({{130, t - 40}, {-1, 0}});
  }
  s.diagnostics.edge_pixels = s.edges.size();
  s.grasps = {grasp(160, 105, 0), grasp(175, 120, std::numbers::pi / 2)};
  return s;
}

sessions::GraspFunction grid() {
  sessions::GraspFunction f;
  f.step = 20;
  f.origin = {120, 80};
  f.raw = cv::Mat(4, 5, CV_64FC1, cv::Scalar(0.2));
  f.smoothed = cv::Mat(4, 5, CV_64FC1, cv::Scalar(0.3));
  f.raw.at<double>(1, 2) = 0.9;
  f.raw_peak = f.cell_center(1, 2);
  f.raw_peak_value = 0.9;
  f.smoothed_peak = f.cell_center(1, 2);
  f.smoothed_peak_value = 0.3;
  f.grasp_depth = 0.68;
  f.sigma_px = 4;
  return f;
}

// A figure kind sized by a knob in inches: its page as its layout measures it, and the drawing.
struct SizedKind {
  std::string name;
  double knob;  // the kind's own
  std::function<PageSize(double knob)> measure;
  std::function<void(double knob, const fs::path& out)> draw;
};

template <typename Layout>
PageSize page_of(const Layout& l) {
  return {l.width_pt, l.height_pt};
}

std::vector<SizedKind> sized_kinds() {
  static const cv::Mat depth = scene();
  static const sessions::CemResult cem = cem_run(), other = cem_run();
  static const sessions::AntipodalSample s = sample();
  static const sessions::GraspFunction f = grid();
  static const std::vector<sessions::Grasp2D> grasps = {grasp(150, 110, 0), grasp(170, 130, 1)};
  static const std::vector<cv::Mat> crops(10, cv::Mat(32, 32, CV_32FC1, cv::Scalar(0.7)));
  static const std::vector<std::string> captions(10, "#1: class 2\nE = 0.50");
  const auto quality = [](double w) {
    QualityFigureOptions o;
    o.dpi = kDpi;
    o.width_in = w;
    return o;
  };
  const auto cem_options = [](double w) {
    CemFigureOptions o;
    o.dpi = kDpi;
    o.panel_width_in = w;
    return o;
  };
  const auto sampling = [](double w) {
    SamplingFigureOptions o;
    o.dpi = kDpi;
    o.width_in = w;
    return o;
  };
  const auto heatmap = [](double w) {
    GraspFunctionFigureOptions o;
    o.dpi = kDpi;
    o.width_in = w;
    return o;
  };
  const auto montage = [](double w) {
    CropMontageOptions o;
    o.dpi = kDpi;
    o.cell_in = w;
    return o;
  };
  const std::vector<const sessions::CemResult*> runs = {&cem, &other};
  return {
      {"grasps", QualityFigureOptions{}.width_in,
       [=](double w) { return page_of(quality_figure_layout(depth, grasps, kCamera, quality(w))); },
       [=](double w, const fs::path& out) {
         write_quality_figure(depth, grasps, {0.2, 0.8}, kCamera, kGripper, quality(w), out);
       }},
      {"cem", CemFigureOptions{}.panel_width_in,
       [=](double w) {
         return page_of(cem_figure_layout(depth, cem, kCamera, kGripper, cem_options(w)));
       },
       [=](double w, const fs::path& out) {
         write_cem_figure(depth, cem, kCamera, kGripper, cem_options(w), out);
       }},
      {"compare", CemFigureOptions{}.panel_width_in,
       [=](double w) {
         return page_of(
             cem_comparison_layout(depth, runs, kCamera, kGripper, cem_options(w), {"one", "two"}));
       },
       [=](double w, const fs::path& out) {
         write_cem_comparison_figure(depth, {"one", "two"}, runs, kCamera, kGripper, cem_options(w),
                                     out);
       }},
      {"sampling", SamplingFigureOptions{}.width_in,
       [=](double w) { return page_of(sampling_figure_layout(depth, s, {}, sampling(w))); },
       [=](double w, const fs::path& out) {
         write_sampling_figure(depth, s, {}, kCamera, kGripper, sampling(w), out);
       }},
      {"heatmap", GraspFunctionFigureOptions{}.width_in,
       [=](double w) { return page_of(grasp_function_figure_layout(depth, f, heatmap(w))); },
       [=](double w, const fs::path& out) {
         write_grasp_function_figure(depth, f, kCamera, heatmap(w), out);
       }},
      {"crops", CropMontageOptions{}.cell_in,
       [=](double w) { return page_of(crop_montage_layout(crops, captions, "crops", montage(w))); },
       [=](double w, const fs::path& out) {
         write_crop_montage(crops, captions, "crops", montage(w), out);
       }},
  };
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) files.push_back(entry.path().filename());
  return files;
}

TEST(FigureSize, EachKindIsDrawnAtThePageItsLayoutMeasures) {
  for (const SizedKind& kind : sized_kinds()) {
    SCOPED_TRACE(kind.name);
    for (const double knob : {kind.knob, kind.knob / 2}) {
      testing::ScratchDir dir;
      const PageSize page = kind.measure(knob);
      kind.draw(knob, dir / "f.png");
      const PngImage png = read_png_image(dir / "f.png");
      EXPECT_EQ(png.width, png_pixels(page.width_pt / kPointsPerInch, kDpi));
      EXPECT_EQ(png.height, png_pixels(page.height_pt / kPointsPerInch, kDpi));
    }
  }
}

TEST(FigureSize, FitsTheWidthOrTheHeightByMeasuringAndWritesNothing) {
  for (const SizedKind& kind : sized_kinds()) {
    SCOPED_TRACE(kind.name);
    for (const std::vector<double>& size : {std::vector<double>{5}, std::vector<double>{9, 3.5}}) {
      testing::ScratchDir dir;
      const double knob = fit_to_size(kind.measure, kind.knob, size, kDpi);
      EXPECT_TRUE(files_in(dir.path()).empty());
      kind.draw(knob, dir / "f.png");
      EXPECT_EQ(files_in(dir.path()), std::vector<fs::path>{"f.png"});
      const PngImage png = read_png_image(dir / "f.png");
      const PageSize page = kind.measure(knob);
      EXPECT_EQ(png.width, png_pixels(page.width_pt / kPointsPerInch, kDpi));
      EXPECT_EQ(png.height, png_pixels(page.height_pt / kPointsPerInch, kDpi));
      EXPECT_LE(png.width, size[0] * kDpi * 1.002);
      if (size.size() == 2) {
        // Held by the height, or by the width; within a step of the height where a legend
        // wraps onto another line as the figure narrows.
        EXPECT_LE(png.height, size[1] * kDpi * 1.002);
        EXPECT_GE(std::max(png.width / size[0], png.height / size[1]), kDpi * 0.85)
            << png.width << " x " << png.height;
      } else {
        EXPECT_GE(png.width, size[0] * kDpi * 0.995);
      }
    }
  }
}

TEST(FigureSize, AnAffinePageFitsToTheWidthAsked) {
  int measured = 0;
  const auto page = [&](double k) {
    ++measured;
    return PageSize{40 + 72 * k, 30 + 36 * k};
  };
  const double knob = fit_to_size(page, 6.4, std::vector<double>{4}, 150);
  EXPECT_NEAR(40 + 72 * knob, 4 * 72, 4 * 72 * 0.005);
  EXPECT_LE(png_pixels((40 + 72 * knob) / kPointsPerInch, 150), 4 * 150 * 1.002);
  EXPECT_LE(measured, 30);
}

TEST(FigureSize, BadSizesAndSizesTooSmallAreErrors) {
  const auto page = [](double k) { return PageSize{200 + 72 * k, 100 + 72 * k}; };
  const auto expect_error = [&](const std::vector<double>& size, const std::string& message) {
    try {
      fit_to_size(page, 3, size, 100);
      ADD_FAILURE() << "no error for " << message;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  const std::string bad = "size: expected W or W,H in inches, positive";
  expect_error({}, bad);
  expect_error({1, 2, 3}, bad);
  expect_error({-1}, bad);
  expect_error({3, 0}, bad);
  // The least page, 200 x 100 pt, is 2.78 x 1.39 in: named rounded up to a tenth.
  expect_error({2},
               "size: the figure's text and margins do not fit 2 in wide; the smallest width that "
               "holds them is 2.8");
  expect_error({3, 0.5},
               "size: the figure's text and margins do not fit 3 x 0.5 in; the smallest size "
               "that holds them is 3,1.4");
}

}  // namespace
}  // namespace graspscope::overlays
