#include "graspscope/export/qualities_file.hpp"

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"

namespace graspscope::exporting {

nlohmann::json QualitySummary::to_json() const {
  return {{"grasps", grasps},
          {"mean_expected_quality", mean_expected_quality},
          {"most_likely_counts", most_likely_counts}};
}

namespace {

nlohmann::json analytic_json(const sessions::AnalyticScore& a,
                             const std::vector<std::string>& object_names) {
  return {{"epsilon", a.epsilon},
          {"robust_epsilon", a.robust_epsilon},
          {"force_closure", a.force_closure},
          {"in_collision", a.in_collision},
          {"object", a.object >= 0 && a.object < static_cast<int>(object_names.size())
                         ? nlohmann::json(object_names[a.object])
                         : nlohmann::json(nullptr)},
          {"contact_failure", sessions::contact_failure_name(a.contact_failure)},
          {"samples", {{"epsilon", a.sample_epsilons}, {"in_collision", a.sample_collisions}}}};
}

}  // namespace

QualitySummary write_qualities_file(const std::vector<ScoredGrasp>& scored,
                                    const nlohmann::json& scorer,
                                    const std::vector<std::string>& object_names,
                                    const std::filesystem::path& out, Manifest& manifest) {
  QualitySummary summary;
  summary.grasps = scored.size();
  const std::size_t classes = scored.empty() ? 0 : scored.front().quality.p.size();
  summary.most_likely_counts.assign(classes, 0);
  nlohmann::json grasps = nlohmann::json::array();
  for (const ScoredGrasp& s : scored) {
    GS_CHECK(s.quality.p.size() == classes, "every grasp has the same number of classes");
    summary.mean_expected_quality += s.quality.expected;
    ++summary.most_likely_counts[s.quality.most_likely];
    nlohmann::json g = {{"id", s.id},
                        {"p", s.quality.p},
                        {"expected_quality", s.quality.expected},
                        {"class", s.quality.most_likely}};
    if (s.analytic) g["analytic"] = analytic_json(*s.analytic, object_names);
    grasps.push_back(std::move(g));
  }
  if (!scored.empty()) summary.mean_expected_quality /= static_cast<double>(scored.size());
  write_json_file(out / "qualities.json",
                  {{"schema", "graspscope.qualities/1"},
                   {"scorer", scorer},
                   {"class_values", classes >= 2 ? sessions::class_values(static_cast<int>(classes))
                                                 : std::vector<double>{}},
                   {"summary", summary.to_json()},
                   {"grasps", grasps}});
  manifest.add("qualities.json",
               "per-grasp class distributions p, expected quality E and most likely class");
  return summary;
}

}  // namespace graspscope::exporting
