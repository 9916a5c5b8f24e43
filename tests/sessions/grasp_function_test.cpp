#include "graspscope/sessions/grasp_function.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>

namespace graspscope::sessions {
namespace {

const render::CameraIntrinsics kCamera;  // fx = 525
constexpr double kAngle = std::numbers::pi / 4;

// E of a grasp: a bump in the image times a preference for the jaw angle pi / 4.
double known_quality(const Grasp2D& g) {
  const double bump = std::exp(-(g.center - Eigen::Vector2d(300, 220)).squaredNorm() / 5000.0);
  return bump * std::pow(std::cos(g.angle - kAngle), 2);
}

struct Case {
  cv::Mat depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(0.7f));
  cv::Mat mask = cv::Mat(480, 640, CV_16UC1, cv::Scalar(0));
  GraspFunctionOptions options;
  AntipodalSamplerOptions sampler;
  Case() {
    mask(cv::Rect(200, 150, 240, 160)) = 1;
    sampler.min_distance_from_border = 45;
  }
  GraspFunction run() const {
    return compute_grasp_function(depth, mask, kCamera, options, 0.05, sampler,
                                  [](const std::vector<Grasp2D>& grasps) {
                                    std::vector<double> e;
                                    for (const auto& g : grasps) e.push_back(known_quality(g));
                                    return e;
                                  });
  }
};

// The normalised Gaussian average at (r, c) over the cells `use` admits, summed directly.
double direct_smoothing(const GraspFunction& f, int r, int c, double sigma_cells,
                        const std::function<bool(int, int)>& use) {
  const int half = static_cast<int>(std::ceil(3 * sigma_cells));
  double num = 0, den = 0;
  for (int dr = -half; dr <= half; ++dr) {
    for (int dc = -half; dc <= half; ++dc) {
      const int rr = r + dr, cc = c + dc;
      if (rr < 0 || cc < 0 || rr >= f.raw.rows || cc >= f.raw.cols || !use(rr, cc)) continue;
      const double w = std::exp(-(dr * dr + dc * dc) / (2 * sigma_cells * sigma_cells));
      num += w * f.raw.at<double>(rr, cc);
      den += w;
    }
  }
  return num / den;
}

TEST(GraspFunction, RawIsTheBestAngleAtEveryGridCentre) {
  Case c;
  const GraspFunction f = c.run();
  // Centres from the 45 px border every 8 px: (640 - 90) / 8 -> 69 columns, (480 - 90) / 8 -> 49.
  EXPECT_EQ(f.raw.cols, 69);
  EXPECT_EQ(f.raw.rows, 49);
  EXPECT_EQ(f.grasps_scored, 69u * 49u * 8u);
  for (int r = 0; r < f.raw.rows; r += 7) {
    for (int col = 0; col < f.raw.cols; col += 5) {
      Grasp2D g;
      g.center = f.cell_center(r, col);
      g.angle = kAngle;
      EXPECT_NEAR(f.raw.at<double>(r, col), known_quality(g), 1e-12);
      EXPECT_NEAR(f.angle.at<double>(r, col), kAngle, 1e-12);
      const bool on =
          g.center.x() >= 200 && g.center.x() < 440 && g.center.y() >= 150 && g.center.y() < 310;
      EXPECT_EQ(f.on_object.at<std::uint8_t>(r, col), on);
    }
  }
  // The raw peak is the cell nearest (300, 220): (45 + 8 * 32, 45 + 8 * 22) = (301, 221).
  EXPECT_EQ(f.raw_peak, Eigen::Vector2d(301, 221));
}

TEST(GraspFunction, CentreDepthsAreReadInTheSamplersDepthWindow) {
  Case c;
  // No return in the 3 x 3 pixels around the centre of cell (10, 20), (205, 125), and a nearer
  // surface two pixels from it.
  const Eigen::Vector2d centre = c.run().cell_center(10, 20);
  const int x = static_cast<int>(centre.x()), y = static_cast<int>(centre.y());
  c.depth(cv::Rect(x - 1, y - 1, 3, 3)) = 0.0f;
  c.depth.at<float>(y, x + 2) = 0.5f;
  c.sampler.depth_window = 1;
  EXPECT_TRUE(std::isnan(c.run().raw.at<double>(10, 20)));
  c.sampler.depth_window = 2;
  const GraspFunction f = c.run();
  Grasp2D g;
  g.center = centre;
  g.angle = kAngle;
  EXPECT_NEAR(f.raw.at<double>(10, 20), known_quality(g), 1e-12);
}

TEST(GraspFunction, SmoothingIsTheGaussianOfTheUncertaintyInPixels) {
  Case c;
  const GraspFunction f = c.run();
  EXPECT_NEAR(f.grasp_depth, 0.72, 1e-7);  // the (float32) surface plus the 0.02 depth offset
  EXPECT_NEAR(f.sigma_px, 0.005 * 525 / f.grasp_depth, 1e-12);
  const double sigma_cells = f.sigma_px / 8;
  for (const auto& [r, col] : {std::pair{22, 32}, {0, 0}, {48, 68}, {13, 20}}) {
    EXPECT_NEAR(f.smoothed.at<double>(r, col),
                direct_smoothing(f, r, col, sigma_cells, [](int, int) { return true; }), 1e-9);
  }
}

TEST(GraspFunction, LeavingOffObjectGraspsOutSmoothsOverTheObjectOnly) {
  Case c;
  c.options.include_off_object = false;
  c.options.sigma = 0.02;  // a wide kernel, so that the edge matters
  const GraspFunction f = c.run();
  const double sigma_cells = f.sigma_px / 8;
  auto on = [&](int r, int col) { return f.on_object.at<std::uint8_t>(r, col) != 0; };
  int checked = 0;
  for (int r = 0; r < f.raw.rows; ++r) {
    for (int col = 0; col < f.raw.cols; ++col) {
      const double v = f.smoothed.at<double>(r, col);
      if (!on(r, col)) {
        EXPECT_TRUE(std::isnan(v)) << r << ", " << col;
        continue;
      }
      EXPECT_NEAR(v, direct_smoothing(f, r, col, sigma_cells, on), 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
  // Including the off-object cells (E near 0 there) pulls the values at the object's edge down.
  Case with_off;
  with_off.options.sigma = 0.02;
  const GraspFunction g = with_off.run();
  EXPECT_LT(g.smoothed.at<double>(14, 20), f.smoothed.at<double>(14, 20));
}

TEST(GraspFunction, OneChosenAngle) {
  Case c;
  c.options.angles = 0;
  c.options.angle = 0.0;
  const GraspFunction f = c.run();
  EXPECT_EQ(f.grasps_scored, 69u * 49u);
  Grasp2D g;
  g.center = f.cell_center(22, 32);
  g.angle = 0.0;
  EXPECT_NEAR(f.raw.at<double>(22, 32), known_quality(g), 1e-12);
}

TEST(GraspFunction, NoDepthLeavesNaNCells) {
  Case c;
  c.depth(cv::Rect(0, 0, 640, 100)) = 0.0f;
  const GraspFunction f = c.run();
  EXPECT_TRUE(std::isnan(f.raw.at<double>(0, 0)));
  EXPECT_TRUE(std::isnan(f.smoothed.at<double>(0, 0)));
  EXPECT_FALSE(std::isnan(f.raw.at<double>(20, 0)));
}

}  // namespace
}  // namespace graspscope::sessions
