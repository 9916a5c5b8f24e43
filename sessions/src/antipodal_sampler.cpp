#include "graspscope/sessions/antipodal_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "depth_window.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/render/depth_inpaint.hpp"

namespace graspscope::sessions {
namespace {

// numpy.gradient at one pixel, as (d/dx, d/dy): central differences inside, one-sided on the
// border.
Eigen::Vector2d gradient_at(const cv::Mat& image, int r, int c) {
  const int r0 = std::max(r - 1, 0), r1 = std::min(r + 1, image.rows - 1);
  const int c0 = std::max(c - 1, 0), c1 = std::min(c + 1, image.cols - 1);
  const double dx = c1 > c0 ? (image.at<float>(r, c1) - image.at<float>(r, c0)) / (c1 - c0) : 0.0;
  const double dy = r1 > r0 ? (image.at<float>(r1, c) - image.at<float>(r0, c)) / (r1 - r0) : 0.0;
  return {dx, dy};
}

// numpy.gradient of a whole image: d/drow and d/dcol.
void gradient(const cv::Mat& image, cv::Mat& d_rows, cv::Mat& d_cols) {
  d_rows.create(image.size(), CV_32FC1);
  d_cols.create(image.size(), CV_32FC1);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const Eigen::Vector2d g = gradient_at(image, r, c);
      d_cols.at<float>(r, c) = static_cast<float>(g.x());
      d_rows.at<float>(r, c) = static_cast<float>(g.y());
    }
  }
}

// Unit contact normals (x, y) per pixel, pointing towards increasing depth; zero where the depth
// is flat.
class NormalField {
 public:
  NormalField(const cv::Mat& depth, const AntipodalSamplerOptions& o)
      : depth_(depth), method_(o.normals) {
    if (method_ == NormalEstimate::kImageGradient) return;
    const int radius = static_cast<int>(3.0 * o.normal_sigma + 0.5);
    const cv::Size kernel(2 * radius + 1, 2 * radius + 1);
    auto blur = [&](const cv::Mat& image) {
      cv::Mat out;
      cv::GaussianBlur(image, out, kernel, o.normal_sigma, o.normal_sigma, cv::BORDER_REFLECT);
      return out;
    };
    cv::Mat d_rows, d_cols;
    if (method_ == NormalEstimate::kSmoothedGradient) {
      // Structure tensor J = G * (grad grad^T): its principal eigenvector is the dominant
      // gradient direction around the pixel.
      gradient(depth, d_rows, d_cols);
      xx_ = blur(d_cols.mul(d_cols));
      xy_ = blur(d_cols.mul(d_rows));
      yy_ = blur(d_rows.mul(d_rows));
      mean_x_ = blur(d_cols);
      mean_y_ = blur(d_rows);
      return;
    }
    // Curvature: the Hessian of the depth smoothed by G; across an edge its eigenvalue of the
    // largest magnitude belongs to the direction across the edge.
    gradient(blur(depth), d_rows, d_cols);
    cv::Mat d_xy_again;
    gradient(d_cols, xy_, xx_);
    gradient(d_rows, yy_, d_xy_again);
    mean_x_ = d_cols;
    mean_y_ = d_rows;
  }

  Eigen::Vector2d at(int r, int c) const {
    if (method_ == NormalEstimate::kImageGradient) {
      const Eigen::Vector2d g = gradient_at(depth_, r, c);
      return g.norm() > 0 ? Eigen::Vector2d(g.normalized()) : Eigen::Vector2d::Zero();
    }
    const double a = xx_.at<float>(r, c), b = xy_.at<float>(r, c), d = yy_.at<float>(r, c);
    const Eigen::Vector2d mean(mean_x_.at<float>(r, c), mean_y_.at<float>(r, c));
    if (!(mean.norm() > 0) || (a == 0 && b == 0 && d == 0)) return Eigen::Vector2d::Zero();
    // [[a, b], [b, d]]: the eigenvector of the larger eigenvalue lies at atan2(2b, a - d) / 2,
    // the other at right angles to it.
    const double theta = 0.5 * std::atan2(2 * b, a - d);
    Eigen::Vector2d n(std::cos(theta), std::sin(theta));
    if (method_ == NormalEstimate::kCurvature) {
      const double half_sum = (a + d) / 2, spread = std::hypot((a - d) / 2, b);
      if (std::abs(half_sum - spread) > std::abs(half_sum + spread))
        n = Eigen::Vector2d(-n.y(), n.x());
    }
    // Point the normal the way the depth increases (off the object).
    return n.dot(mean) < 0 ? Eigen::Vector2d(-n) : n;
  }

 private:
  const cv::Mat& depth_;
  NormalEstimate method_;
  cv::Mat xx_, xy_, yy_, mean_x_, mean_y_;
};

// The angle between two grasp axes, ignoring direction (a grasp at a and a + pi is the same).
double axis_angle(const Grasp2D& a, const Grasp2D& b) {
  return std::acos(std::clamp(std::abs(a.axis().dot(b.axis())), 0.0, 1.0));
}

// What the stages after the edges read: the depth and its smoothed copy (H x W float32 metres),
// the optional object mask and the camera.
struct SamplerImages {
  const cv::Mat& depth;
  const cv::Mat& smoothed;
  const cv::Mat& mask;
  const render::CameraIntrinsics& k;
  double max_opening;  // metres
};

// scipy.ndimage.gaussian_filter: reflect border, kernel radius 4 sigma.
cv::Mat smooth_depth(const cv::Mat& depth, double sigma) {
  cv::Mat smoothed = depth.clone();
  if (sigma > 0) {
    const int radius = static_cast<int>(4.0 * sigma + 0.5);
    cv::GaussianBlur(depth, smoothed, cv::Size(2 * radius + 1, 2 * radius + 1), sigma, sigma,
                     cv::BORDER_REFLECT);
  }
  return smoothed;
}

// A pixel without depth is an edge (as in gqcnn) only where it borders a return: the outline of
// a hole, not the whole empty background of a render without a table.
bool borders_a_return(const cv::Mat& image, int r, int c) {
  for (const auto& [dr, dc] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
    const int nr = r + dr, nc = c + dc;
    if (nr >= 0 && nr < image.rows && nc >= 0 && nc < image.cols && image.at<float>(nr, nc) > 0)
      return true;
  }
  return false;
}

// The edges of the downsampled smoothed depth at full resolution, with their normals; those off
// the mask or without a normal are counted and dropped.
std::vector<EdgePoint> find_edges(const cv::Mat& depth, const cv::Mat& smoothed,
                                  const cv::Mat& mask, const AntipodalSamplerOptions& o,
                                  SamplerDiagnostics& diag) {
  cv::Mat small;
  cv::resize(smoothed, small, cv::Size(smoothed.cols / o.downsample, smoothed.rows / o.downsample),
             0, 0, cv::INTER_LINEAR);
  cv::Mat g_rows, g_cols;
  gradient(small, g_rows, g_cols);
  const NormalField normals(smoothed, o);
  std::vector<EdgePoint> edges;
  for (int r = 0; r < small.rows; ++r) {
    for (int c = 0; c < small.cols; ++c) {
      const float gr = g_rows.at<float>(r, c), gc = g_cols.at<float>(r, c);
      const bool steep = std::hypot(gr, gc) > o.depth_gradient_threshold;
      const bool hole_outline = !(small.at<float>(r, c) > 0) && borders_a_return(small, r, c);
      if (!steep && !hole_outline) continue;
      const int fr = r * o.downsample, fc = c * o.downsample;
      if (!on_mask(mask, fr, fc)) {
        ++diag.edge_pixels_off_mask;
        continue;
      }
      if (!(depth.at<float>(fr, fc) > 0)) {  // no return: a contact needs the surface's depth
        ++diag.edge_pixels_without_return;
        continue;
      }
      const Eigen::Vector2d normal = normals.at(fr, fc);
      if (!(normal.norm() > 0)) {
        ++diag.edge_pixels_without_normal;
        continue;
      }
      edges.push_back({Eigen::Vector2d(fc, fr), normal});
    }
  }
  return edges;
}

// The gripper's opening in pixels at the nearest depth on the mask (at 1 m without any): no
// grasp is wider.
double max_width_px(const SamplerImages& images) {
  double nearest = std::numeric_limits<double>::infinity();
  for (int r = 0; r < images.depth.rows; ++r) {
    for (int c = 0; c < images.depth.cols; ++c) {
      const float d = images.depth.at<float>(r, c);
      if (d > 0 && on_mask(images.mask, r, c)) nearest = std::min<double>(nearest, d);
    }
  }
  Grasp2D widest;
  widest.depth = std::isfinite(nearest) ? nearest : 1.0;
  widest.width = images.max_opening;
  return widest.width_px(images.k);
}

// Only pairs closer than the opening can grasp: the edges binned in cells of that size, so that
// each edge is paired with those of its own and the eight neighbouring cells.
class EdgeGrid {
 public:
  EdgeGrid(const std::vector<EdgePoint>& edges, double cell, cv::Size image)
      : cell_(cell),
        width_(static_cast<int>(image.width / cell) + 1),
        height_(static_cast<int>(image.height / cell) + 1),
        cells_(static_cast<std::size_t>(width_) * height_) {
    for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
      const auto [cx, cy] = cell_of(edges[i].pixel);
      cells_[static_cast<std::size_t>(cy) * width_ + cx].push_back(i);
    }
  }

  // visit(j) for every edge j in the cell of p and its neighbours, cell by cell.
  template <typename Visit>
  void for_each_near(const Eigen::Vector2d& p, Visit visit) const {
    const auto [cx, cy] = cell_of(p);
    for (int gy = std::max(cy - 1, 0); gy <= std::min(cy + 1, height_ - 1); ++gy)
      for (int gx = std::max(cx - 1, 0); gx <= std::min(cx + 1, width_ - 1); ++gx)
        for (const int j : cells_[static_cast<std::size_t>(gy) * width_ + gx]) visit(j);
  }

 private:
  std::pair<int, int> cell_of(const Eigen::Vector2d& p) const {
    return {std::min(static_cast<int>(p.x() / cell_), width_ - 1),
            std::min(static_cast<int>(p.y() / cell_), height_ - 1)};
  }

  double cell_;
  int width_, height_;
  std::vector<std::vector<int>> cells_;
};

// The ordered pairs (i, j) of edges closer than the opening whose normals lie in each other's
// friction cone about the grasp axis, sorted.
std::vector<std::pair<int, int>> antipodal_pairs(const std::vector<EdgePoint>& edges,
                                                 double max_width_px, double friction,
                                                 cv::Size image, SamplerDiagnostics& diag) {
  // The friction cone's half-angle atan(mu): a contact normal within it of the axis has
  // normal . axis > cos(atan(mu)); two normals opposed within it have n1 . n2 < -cos(atan(mu)).
  const double cos_cone = std::cos(std::atan(friction));
  std::vector<std::pair<int, int>> antipodal;
  const int n = static_cast<int>(edges.size());
  diag.pairs = n > 1 ? static_cast<std::size_t>(n) * (n - 1) : 0;
  const EdgeGrid grid(edges, std::max(max_width_px, 1.0), image);
  const double max_squared = max_width_px * max_width_px;
  for (int i = 0; i < n; ++i) {
    const EdgePoint& a = edges[i];
    grid.for_each_near(a.pixel, [&](int j) {
      const EdgePoint& b = edges[j];
      const Eigen::Vector2d v = a.pixel - b.pixel;
      const double squared = v.squaredNorm();
      if (!(squared > 0 && squared < max_squared)) return;
      ++diag.pairs_within_width;
      if (a.normal.dot(b.normal) >= -cos_cone) return;
      ++diag.pairs_opposed;
      const Eigen::Vector2d axis = v / std::sqrt(squared);
      if (a.normal.dot(axis) > cos_cone && b.normal.dot(-axis) > cos_cone)
        antipodal.emplace_back(i, j);
    });
  }
  // Cell order is not index order: sort, so the draws do not depend on the binning.
  std::sort(antipodal.begin(), antipodal.end());
  diag.pairs_antipodal = antipodal.size();
  return antipodal;
}

// The grasp with its contacts at two edge pixels (its depth still to draw), or nothing (counted)
// when they lie farther apart in 3-D than the opening or its centre is too near the border.
std::optional<Grasp2D> grasp_on_contacts(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                                         const SamplerImages& images,
                                         const AntipodalSamplerOptions& o,
                                         SamplerDiagnostics& diag) {
  const cv::Mat& depth = images.depth;
  const Eigen::Vector3d x1 =
      images.k.deproject(p1, depth.at<float>(static_cast<int>(p1.y()), static_cast<int>(p1.x())));
  const Eigen::Vector3d x2 =
      images.k.deproject(p2, depth.at<float>(static_cast<int>(p2.y()), static_cast<int>(p2.x())));
  if ((x2 - x1).norm() > images.max_opening) {
    ++diag.rejected_width;
    return std::nullopt;
  }
  Grasp2D g;
  g.center = (p1 + p2) / 2;
  const Eigen::Vector2d d = p2 - p1;
  g.angle = std::atan2(d.y(), d.x());
  g.width = images.max_opening;
  g.contacts = std::array<Eigen::Vector2d, 2>{p1, p2};
  const int border = o.min_distance_from_border;
  if (g.center.x() < border || g.center.x() >= depth.cols - border || g.center.y() < border ||
      g.center.y() >= depth.rows - border) {
    ++diag.rejected_border;
    return std::nullopt;
  }
  return g;
}

bool too_close(const std::vector<Grasp2D>& kept, const Grasp2D& g,
               const AntipodalSamplerOptions& o) {
  return std::any_of(kept.begin(), kept.end(), [&](const Grasp2D& k) {
    return (k.center - g.center).norm() + o.angle_distance_weight * axis_angle(k, g) <=
           o.min_grasp_distance;
  });
}

// As gqcnn: up to max_rejection_samples distinct pairs in random order (a partial shuffle of
// antipodal), each a grasp unless rejected, until num_grasps are kept.
std::vector<Grasp2D> draw_grasps(std::vector<std::pair<int, int>>& antipodal,
                                 const std::vector<EdgePoint>& edges, const SamplerImages& images,
                                 int num_grasps, const AntipodalSamplerOptions& o,
                                 RandomStream& random, SamplerDiagnostics& diag) {
  std::vector<Grasp2D> grasps;
  const std::size_t draws = std::min<std::size_t>(antipodal.size(), o.max_rejection_samples);
  for (std::size_t draw = 0; draw < draws && static_cast<int>(grasps.size()) < num_grasps; ++draw) {
    std::uniform_int_distribution<std::size_t> pick(draw, antipodal.size() - 1);
    std::swap(antipodal[draw], antipodal[pick(random.engine())]);
    ++diag.draws;
    const auto [i, j] = antipodal[draw];
    std::optional<Grasp2D> g = grasp_on_contacts(edges[i].pixel, edges[j].pixel, images, o, diag);
    if (!g) continue;
    // The nearest (smoothed) depth on the mask in a small window at the centre, where the
    // camera has a return there.
    const double centre_depth =
        nearest_depth(images.depth, g->center, o.depth_window, images.mask) > 0
            ? nearest_depth(images.smoothed, g->center, o.depth_window, images.mask)
            : 0.0;
    if (!(centre_depth > 0)) {
      ++diag.rejected_depth;
      continue;
    }
    g->depth = centre_depth + random.uniform(o.min_depth_offset, o.max_depth_offset);
    if (too_close(grasps, *g, o)) {
      ++diag.rejected_too_close;
      continue;
    }
    grasps.push_back(*g);
  }
  return grasps;
}

}  // namespace

void AntipodalSamplerOptions::validate(const std::string& source) const {
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw Error(source + ": sampler." + what);
  };
  require(std::isfinite(friction) && friction > 0, "friction must be positive");
  require(std::isfinite(depth_gradient_threshold) && depth_gradient_threshold > 0,
          "depth_gradient_threshold must be positive metres");
  require(std::isfinite(gaussian_sigma) && gaussian_sigma >= 0 && gaussian_sigma <= 100,
          "gaussian_sigma must be 0..100 pixels");
  require(downsample >= 1 && downsample <= 16, "downsample must be 1..16");
  require(max_rejection_samples >= 1, "max_rejection_samples must be >= 1");
  require(min_distance_from_border >= 0, "min_distance_from_border must be >= 0 pixels");
  require(std::isfinite(min_depth_offset) && std::isfinite(max_depth_offset) &&
              min_depth_offset <= max_depth_offset,
          "depth offsets need min_depth_offset <= max_depth_offset");
  require(min_grasp_distance >= 0 && angle_distance_weight >= 0,
          "min_grasp_distance and angle_distance_weight must be >= 0");
  require(depth_window >= 1, "depth_window must be >= 1 pixel");
  require(std::isfinite(normal_sigma) && normal_sigma > 0 && normal_sigma <= 100,
          "normal_sigma must be in (0, 100] pixels");
}

namespace {

// The sampler's rejections of drawn pairs, the commonest first, each with the option that sets it.
std::string rejections(const SamplerDiagnostics& d) {
  std::vector<std::pair<std::size_t, std::string>> counts{
      {d.rejected_too_close, "too close to a grasp already kept (sampler.min_grasp_distance)"},
      {d.rejected_border, "centred too near the image border (sampler.min_distance_from_border)"},
      {d.rejected_depth, "without depth at the centre"},
      {d.rejected_width, "contacts wider apart in 3-D than the gripper opens"}};
  std::stable_sort(counts.begin(), counts.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string text;
  for (const auto& [count, why] : counts) {
    if (count == 0) continue;
    text += (text.empty() ? "" : ", ") + std::to_string(count) + " " + why;
  }
  return text;
}

// The stage where the grasps ran out: a stage before the draws that left no antipodal pair, or
// the draws (the pool of antipodal pairs all drawn, or sampler.max_rejection_samples spent) with
// what rejected them.
std::string dry_stage(const SamplerDiagnostics& d) {
  if (d.edge_pixels == 0 && d.edge_pixels_off_mask > 0)
    return "every edge lies off the object mask";
  if (d.edge_pixels == 0) return "no edges: the depth image is flat at this threshold";
  if (d.pairs_within_width == 0)
    return "every pair of edge points is wider apart than the gripper opening";
  if (d.pairs_opposed == 0) return "no pair of edge points within the opening faces each other";
  if (d.pairs_antipodal == 0) return "no pair lies in both friction cones";
  std::string text = d.draws < d.pairs_antipodal
                         ? "the draws ran out (" + std::to_string(d.draws) +
                               " drawn, as many as sampler.max_rejection_samples allows, of " +
                               std::to_string(d.pairs_antipodal) + " antipodal pairs)"
                         : "the antipodal pairs ran out (all " + std::to_string(d.pairs_antipodal) +
                               " drawn, from " + std::to_string(d.edge_pixels) + " edge pixels)";
  const std::string rejected = rejections(d);
  if (!rejected.empty()) text += "; rejected: " + rejected;
  return text;
}

}  // namespace

std::string SamplerDiagnostics::summary() const {
  std::ostringstream out;
  out << edge_pixels << " edge pixels";
  if (edge_pixels_off_mask > 0) out << " (" << edge_pixels_off_mask << " off the mask dropped)";
  if (edge_pixels_without_normal > 0)
    out << " (" << edge_pixels_without_normal << " without a gradient direction dropped)";
  if (edge_pixels_without_return > 0)
    out << " (" << edge_pixels_without_return << " without a return dropped)";
  out << ", " << pairs_within_width << " of " << pairs << " pairs within the opening, "
      << pairs_opposed << " with opposed normals, " << pairs_antipodal << " antipodal; " << draws
      << " drawn: " << rejected_width << " too wide in 3-D, " << rejected_border
      << " near the border, " << rejected_depth << " without depth, " << rejected_too_close
      << " too close to another; " << accepted << " grasps";
  if (accepted == 0) out << " (no grasps: " << dry_stage(*this) << ")";
  return out.str();
}

std::string SamplerDiagnostics::shortfall(std::size_t asked) const {
  if (accepted >= asked) return "";
  return std::to_string(accepted) + " of " + std::to_string(asked) +
         " antipodal grasps asked; the sampler ran dry: " + dry_stage(*this);
}

nlohmann::json SamplerDiagnostics::to_json() const {
  return {{"edge_pixels", edge_pixels},
          {"edge_pixels_off_mask", edge_pixels_off_mask},
          {"edge_pixels_without_normal", edge_pixels_without_normal},
          {"edge_pixels_without_return", edge_pixels_without_return},
          {"pixels_without_return", pixels_without_return},
          {"pairs", pairs},
          {"pairs_opposed", pairs_opposed},
          {"pairs_within_width", pairs_within_width},
          {"pairs_antipodal", pairs_antipodal},
          {"draws", draws},
          {"rejected_width", rejected_width},
          {"rejected_border", rejected_border},
          {"rejected_depth", rejected_depth},
          {"rejected_too_close", rejected_too_close},
          {"accepted", accepted},
          {"summary", summary()}};
}

AntipodalSample sample_antipodal_grasps(const cv::Mat& depth, const render::CameraIntrinsics& k,
                                        int num_grasps, const AntipodalSamplerOptions& o,
                                        double max_opening, RandomStream& random,
                                        const cv::Mat& mask) {
  o.validate("sampler");
  if (!std::isfinite(max_opening) || max_opening <= 0)
    throw Error("gripper.max_opening must be positive metres, got " + std::to_string(max_opening));
  GS_CHECK(depth.type() == CV_32FC1, "depth must be float32");
  GS_CHECK(mask.empty() || mask.size() == depth.size(), "mask must match the depth image");
  AntipodalSample result;
  SamplerDiagnostics& diag = result.diagnostics;

  // 1. Fill the holes (when asked), smooth and find edges on the downsampled image.
  diag.pixels_without_return = render::count_no_return(depth);
  if (o.inpaint && diag.pixels_without_return > 0) result.inpainted = render::inpaint_depth(depth);
  const cv::Mat smoothed =
      smooth_depth(result.inpainted.empty() ? depth : result.inpainted, o.gaussian_sigma);
  result.edges = find_edges(depth, smoothed, mask, o, diag);
  diag.edge_pixels = result.edges.size();

  // 2. Candidate contact pairs.
  const SamplerImages images{depth, smoothed, mask, k, max_opening};
  std::vector<std::pair<int, int>> antipodal =
      antipodal_pairs(result.edges, max_width_px(images), o.friction, depth.size(), diag);
  if (antipodal.empty() || num_grasps <= 0) return result;

  // 3. Rejection sampling of grasps from the antipodal pairs.
  result.grasps = draw_grasps(antipodal, result.edges, images, num_grasps, o, random, diag);
  diag.accepted = result.grasps.size();
  return result;
}

}  // namespace graspscope::sessions
