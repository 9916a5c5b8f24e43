#include "graspscope/sessions/wrench_hull.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

constexpr int kDim = 6;
// Relative to the largest wrench: below this a distance counts as zero.
constexpr double kRelativeTolerance = 1e-10;

// A simplicial facet: its six vertices as a bit mask over the wrenches (so ridges are masks
// too), its outward unit normal and its offset (the signed distance of its plane from the
// origin, positive when the origin is behind it).
struct Facet {
  std::uint64_t vertices = 0;
  Wrench normal;
  double offset = 0.0;
};

// The unit normal of the hyperplane through six points (null vector of the five differences,
// Gauss-Jordan with full pivoting); nullopt when they are affinely dependent.
std::optional<Wrench> hyperplane_normal(const std::array<const Wrench*, kDim>& points,
                                        double tolerance) {
  double a[kDim - 1][kDim];
  for (int r = 0; r < kDim - 1; ++r)
    for (int c = 0; c < kDim; ++c) a[r][c] = (*points[r + 1])[c] - (*points[0])[c];
  int column[kDim] = {0, 1, 2, 3, 4, 5};
  for (int k = 0; k < kDim - 1; ++k) {
    int pr = k, pc = k;
    for (int r = k; r < kDim - 1; ++r)
      for (int c = k; c < kDim; ++c)
        if (std::abs(a[r][c]) > std::abs(a[pr][pc])) pr = r, pc = c;
    if (std::abs(a[pr][pc]) <= tolerance) return std::nullopt;
    if (pr != k)
      for (int c = 0; c < kDim; ++c) std::swap(a[k][c], a[pr][c]);
    if (pc != k) {
      for (int r = 0; r < kDim - 1; ++r) std::swap(a[r][k], a[r][pc]);
      std::swap(column[k], column[pc]);
    }
    for (int r = 0; r < kDim - 1; ++r) {
      if (r == k) continue;
      const double f = a[r][k] / a[k][k];
      if (f == 0.0) continue;
      for (int c = k; c < kDim; ++c) a[r][c] -= f * a[k][c];
    }
  }
  // Row k reads a[k][k] x_k + a[k][5] x_5 = 0 in pivoted columns; x_5 = 1.
  Wrench n;
  n[column[kDim - 1]] = 1.0;
  for (int k = 0; k < kDim - 1; ++k) n[column[k]] = -a[k][kDim - 1] / a[k][k];
  return n.normalized();
}

class InnerPolytope {
 public:
  InnerPolytope(std::span<const Wrench> wrenches, double tolerance)
      : wrenches_(wrenches), tolerance_(tolerance) {}

  // Seven affinely independent wrenches, each furthest from the span of those before; false when
  // the wrenches are flat.
  bool start() {
    std::array<int, kDim + 1> chosen{};
    Wrench mean = Wrench::Zero();
    for (const Wrench& w : wrenches_) mean += w;
    mean /= static_cast<double>(wrenches_.size());
    chosen[0] = furthest_from(mean);
    Eigen::Matrix<double, kDim, kDim> basis;  // orthonormal columns, the first k used
    for (int k = 0; k < kDim; ++k) {
      int best = -1;
      double best_norm = tolerance_;
      Wrench best_residual;
      for (int i = 0; i < static_cast<int>(wrenches_.size()); ++i) {
        Wrench r = wrenches_[i] - wrenches_[chosen[0]];
        for (int j = 0; j < k; ++j) r -= basis.col(j).dot(r) * basis.col(j);
        const double norm = r.norm();
        if (norm > best_norm) best = i, best_norm = norm, best_residual = r;
      }
      if (best < 0) return false;
      chosen[k + 1] = best;
      basis.col(k) = best_residual / best_norm;
    }
    interior_ = Wrench::Zero();
    std::uint64_t all = 0;
    for (int i : chosen) {
      interior_ += wrenches_[i];
      all |= bit(i);
    }
    interior_ /= kDim + 1.0;
    used_ = all;
    for (int i : chosen)
      if (!add_facet(all & ~bit(i))) return false;
    return true;
  }

  WrenchHullResult solve() {
    WrenchHullResult result;
    result.full_dimensional = true;
    for (;;) {
      const Facet* nearest = &facets_.front();
      for (const Facet& f : facets_)
        if (f.offset < nearest->offset) nearest = &f;
      int support = 0;
      double height = -INFINITY;
      for (int i = 0; i < static_cast<int>(wrenches_.size()); ++i) {
        const double h = nearest->normal.dot(wrenches_[i]);
        if (h > height) height = h, support = i;
      }
      if (height - nearest->offset <= tolerance_ || (used_ & bit(support))) {
        result.vertices = std::popcount(used_);
        result.contains_origin = nearest->offset > tolerance_;
        result.radius = result.contains_origin ? nearest->offset : 0.0;
        return result;
      }
      if (!add_vertex(support)) {
        result.full_dimensional = false;  // numerically flat: no trustworthy facet
        return result;
      }
    }
  }

 private:
  static std::uint64_t bit(int i) { return std::uint64_t{1} << i; }

  int furthest_from(const Wrench& point) const {
    int best = 0;
    for (int i = 1; i < static_cast<int>(wrenches_.size()); ++i)
      if ((wrenches_[i] - point).squaredNorm() > (wrenches_[best] - point).squaredNorm()) best = i;
    return best;
  }

  bool add_facet(std::uint64_t vertices) {
    std::array<const Wrench*, kDim> points{};
    int k = 0;
    for (std::uint64_t rest = vertices; rest != 0; rest &= rest - 1)
      points[k++] = &wrenches_[std::countr_zero(rest)];
    const std::optional<Wrench> normal = hyperplane_normal(points, tolerance_ * 1e-3);
    if (!normal) return false;
    Facet f{vertices, *normal, normal->dot(*points[0])};
    if (f.normal.dot(interior_) > f.offset) {  // orient away from the interior
      f.normal = -f.normal;
      f.offset = -f.offset;
    }
    facets_.push_back(f);
    return true;
  }

  // Beneath-beyond: the facets the wrench sees go; each ridge between a seen and an unseen facet
  // (a ridge of exactly one seen facet) makes a new facet with it.
  bool add_vertex(int index) {
    const Wrench& w = wrenches_[index];
    seen_ridges_.clear();
    std::size_t kept = 0;
    for (std::size_t i = 0; i < facets_.size(); ++i) {
      const Facet& f = facets_[i];
      if (f.normal.dot(w) - f.offset > tolerance_) {
        for (std::uint64_t rest = f.vertices; rest != 0; rest &= rest - 1)
          seen_ridges_.push_back(f.vertices & ~(rest & -rest));
      } else {
        facets_[kept++] = f;
      }
    }
    facets_.resize(kept);
    std::sort(seen_ridges_.begin(), seen_ridges_.end());
    used_ |= bit(index);
    for (std::size_t i = 0; i < seen_ridges_.size();) {
      std::size_t j = i + 1;
      while (j < seen_ridges_.size() && seen_ridges_[j] == seen_ridges_[i]) ++j;
      if (j - i == 1 && !add_facet(seen_ridges_[i] | bit(index))) return false;
      i = j;
    }
    return !facets_.empty();
  }

  std::span<const Wrench> wrenches_;
  double tolerance_;
  Wrench interior_;
  std::uint64_t used_ = 0;
  std::vector<Facet> facets_;
  std::vector<std::uint64_t> seen_ridges_;
};

}  // namespace

WrenchHullResult origin_ball_in_hull(std::span<const Wrench> wrenches) {
  GS_CHECK(wrenches.size() <= kMaxHullWrenches, "too many wrenches for the hull's bit masks");
  double scale = 0.0;
  for (const Wrench& w : wrenches) scale = std::max(scale, w.norm());
  if (wrenches.size() < kDim + 1 || !(scale > 0)) return {};
  InnerPolytope polytope(wrenches, kRelativeTolerance * scale);
  if (!polytope.start()) return {};
  return polytope.solve();
}

}  // namespace graspscope::sessions
