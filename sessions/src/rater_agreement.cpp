#include "graspscope/sessions/rater_agreement.hpp"

#include <numeric>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {

std::optional<double> cohen_kappa(std::span<const int> a, std::span<const int> b, int categories) {
  GS_CHECK(a.size() == b.size(), "two raters of the same items");
  const std::size_t n = a.size();
  if (n == 0) return std::nullopt;
  std::vector<double> pa(categories, 0.0), pb(categories, 0.0);
  double observed = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    GS_CHECK(a[i] >= 0 && a[i] < categories && b[i] >= 0 && b[i] < categories, "categories");
    observed += a[i] == b[i];
    pa[a[i]] += 1.0 / n;
    pb[b[i]] += 1.0 / n;
  }
  observed /= n;
  double expected = 0.0;
  for (int c = 0; c < categories; ++c) expected += pa[c] * pb[c];
  if (expected >= 1.0) return std::nullopt;
  return (observed - expected) / (1.0 - expected);
}

std::optional<double> fleiss_kappa(const std::vector<std::vector<int>>& counts) {
  if (counts.empty()) return std::nullopt;
  const std::size_t categories = counts.front().size();
  const int raters = std::accumulate(counts.front().begin(), counts.front().end(), 0);
  GS_CHECK(raters >= 2, "at least two raters an item");
  std::vector<double> share(categories, 0.0);
  double agreement = 0.0;
  for (const std::vector<int>& item : counts) {
    GS_CHECK(item.size() == categories && std::accumulate(item.begin(), item.end(), 0) == raters,
             "every item has the same raters");
    double pairs = 0.0;
    for (std::size_t c = 0; c < categories; ++c) {
      pairs += static_cast<double>(item[c]) * (item[c] - 1);
      share[c] += item[c];
    }
    agreement += pairs / (static_cast<double>(raters) * (raters - 1));
  }
  const double items = static_cast<double>(counts.size());
  agreement /= items;
  double chance = 0.0;
  for (double& s : share) {
    s /= items * raters;
    chance += s * s;
  }
  if (chance >= 1.0) return std::nullopt;
  return (agreement - chance) / (1.0 - chance);
}

}  // namespace graspscope::sessions
