#include "graspscope/sessions/grasp_function.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "depth_window.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The first cell of the largest finite value, in pixels.
void peak(const GraspFunction& f, const cv::Mat& grid, Eigen::Vector2d& at, double& value) {
  value = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const double v = grid.at<double>(r, c);
      if (std::isfinite(v) && v > value) value = v, at = f.cell_center(r, c);
    }
  }
  if (!std::isfinite(value)) value = kNaN;
}

}  // namespace

Eigen::Vector2d GraspFunction::cell_center(int row, int col) const {
  return origin + step * Eigen::Vector2d(col, row);
}

GraspFunction compute_grasp_function(const cv::Mat& depth, const cv::Mat& mask,
                                     const render::CameraIntrinsics& k,
                                     const GraspFunctionOptions& o, double gripper_width,
                                     const AntipodalSamplerOptions& sampler,
                                     const GraspFunctionScorer& score) {
  GS_CHECK(depth.type() == CV_32FC1, "depth must be float32");
  GS_CHECK(o.step >= 1 && o.angles >= 0, "grasp function options");
  GraspFunction f;
  f.step = o.step;
  const int border = sampler.min_distance_from_border;
  f.origin = Eigen::Vector2d(border, border);
  const int rows = std::max(0, (depth.rows - 2 * border + o.step - 1) / o.step);
  const int cols = std::max(0, (depth.cols - 2 * border + o.step - 1) / o.step);
  f.raw = cv::Mat(rows, cols, CV_64FC1, cv::Scalar(kNaN));
  f.angle = cv::Mat(rows, cols, CV_64FC1, cv::Scalar(kNaN));
  f.on_object = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(0));
  std::vector<double> angles;
  if (o.angles == 0) angles = {o.angle};
  for (int a = 0; a < o.angles; ++a) angles.push_back(std::numbers::pi * a / o.angles);

  std::vector<Grasp2D> grasps;
  std::vector<int> cells;  // r * cols + c of each grasp
  std::vector<double> object_depths;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Eigen::Vector2d centre = f.cell_center(r, c);
      const int y = static_cast<int>(centre.y()), x = static_cast<int>(centre.x());
      const double surface = nearest_depth(depth, centre, sampler.depth_window);
      if (!(surface > 0)) continue;
      const bool on = on_mask(mask, y, x);
      f.on_object.at<std::uint8_t>(r, c) = on;
      if (on) object_depths.push_back(surface + o.depth_offset);
      for (const double angle : angles) {
        Grasp2D g;
        g.center = centre;
        g.angle = angle;
        g.depth = surface + o.depth_offset;
        g.width = gripper_width;
        grasps.push_back(g);
        cells.push_back(r * cols + c);
      }
    }
  }
  const std::vector<double> e = grasps.empty() ? std::vector<double>() : score(grasps);
  GS_CHECK(e.size() == grasps.size(), "one value per grasp");
  f.grasps_scored = grasps.size();
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    double& best = f.raw.at<double>(cells[i] / cols, cells[i] % cols);
    if (std::isnan(best) || e[i] > best) {
      best = e[i];
      f.angle.at<double>(cells[i] / cols, cells[i] % cols) = grasps[i].angle;
    }
  }

  // Normalised convolution: the kernel's weight only where the grid has a value (and, when
  // off-object grasps are left out, only on the objects).
  if (object_depths.empty())
    for (const Grasp2D& g : grasps) object_depths.push_back(g.depth);
  if (!object_depths.empty()) {
    std::nth_element(object_depths.begin(), object_depths.begin() + object_depths.size() / 2,
                     object_depths.end());
    f.grasp_depth = object_depths[object_depths.size() / 2];
  }
  f.sigma_px = f.grasp_depth > 0 ? o.sigma * k.fx / f.grasp_depth : 0.0;
  cv::Mat weight(rows, cols, CV_64FC1, cv::Scalar(0.0)), weighted(rows, cols, CV_64FC1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double v = f.raw.at<double>(r, c);
      const bool used =
          std::isfinite(v) && (o.include_off_object || f.on_object.at<std::uint8_t>(r, c));
      weight.at<double>(r, c) = used;
      weighted.at<double>(r, c) = used ? v : 0.0;
    }
  }
  const double sigma_cells = f.sigma_px / o.step;
  f.smoothed = cv::Mat(rows, cols, CV_64FC1, cv::Scalar(kNaN));
  if (rows > 0 && cols > 0) {
    cv::Mat num = weighted.clone(), den = weight.clone();
    if (sigma_cells > 1e-3) {
      const int half = static_cast<int>(std::ceil(3 * sigma_cells));
      const cv::Size size(2 * half + 1, 2 * half + 1);
      cv::GaussianBlur(weighted, num, size, sigma_cells, sigma_cells, cv::BORDER_CONSTANT);
      cv::GaussianBlur(weight, den, size, sigma_cells, sigma_cells, cv::BORDER_CONSTANT);
    }
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        if (weight.at<double>(r, c) > 0 && den.at<double>(r, c) > 1e-12)
          f.smoothed.at<double>(r, c) = num.at<double>(r, c) / den.at<double>(r, c);
      }
    }
  }
  peak(f, f.raw, f.raw_peak, f.raw_peak_value);
  peak(f, f.smoothed, f.smoothed_peak, f.smoothed_peak_value);
  return f;
}

}  // namespace graspscope::sessions
