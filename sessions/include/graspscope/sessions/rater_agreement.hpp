// Agreement between people who labelled the same items with categories: Cohen's kappa of two
// (unweighted, as scikit-learn's cohen_kappa_score) and Fleiss' kappa of any number (Fleiss
// 1971), each chance-corrected: 1 full agreement, 0 what chance gives.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

// a, b: the two raters' categories (0 .. categories-1) of the same items. Nothing when it is
// undefined: no items, or chance agreement of 1 (both gave one and the same category to all).
GRASPSCOPE_SESSIONS_API std::optional<double> cohen_kappa(std::span<const int> a,
                                                          std::span<const int> b, int categories);

// counts[i][c]: how many raters gave item i category c; every item has the same number of
// raters, at least 2. Nothing when it is undefined (no items, or every rating one category).
GRASPSCOPE_SESSIONS_API std::optional<double> fleiss_kappa(
    const std::vector<std::vector<int>>& counts);

}  // namespace graspscope::sessions
