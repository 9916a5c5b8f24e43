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

QualitySummary write_qualities_file(const std::vector<std::int64_t>& ids,
                                    const std::vector<sessions::GraspScore>& scored,
                                    const nlohmann::json& scorer,
                                    const std::vector<std::string>& object_names,
                                    const std::filesystem::path& out, Manifest& manifest) {
  GS_CHECK(ids.size() == scored.size(), "an id for every score");
  QualitySummary summary;
  summary.grasps = scored.size();
  const std::size_t classes = scored.empty() ? 0 : scored.front().quality.p.size();
  summary.most_likely_counts.assign(classes, 0);
  nlohmann::json grasps = nlohmann::json::array();
  for (std::size_t i = 0; i < scored.size(); ++i) {
    const sessions::GraspScore& s = scored[i];
    GS_CHECK(s.quality.p.size() == classes, "every grasp has the same number of classes");
    summary.mean_expected_quality += s.quality.expected;
    ++summary.most_likely_counts[s.quality.most_likely];
    nlohmann::json g = {{"id", ids[i]},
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

QualitiesFile read_qualities_file(const std::filesystem::path& path) {
  const nlohmann::json j = read_json_file(path);
  if (!has_schema(j, "graspscope.qualities/1"))
    throw_file_error(path,
                     "not a qualities file (schema graspscope.qualities/1, as `score` writes)");
  QualitiesFile file;
  try {
    file.scorer = j.at("scorer");
    file.class_values = j.at("class_values").get<std::vector<double>>();
    for (const nlohmann::json& g : j.at("grasps")) {
      sessions::Quality q;
      q.p = g.at("p").get<std::vector<double>>();
      q.expected = g.at("expected_quality").get<double>();
      q.most_likely = g.at("class").get<int>();
      if (q.p.size() != file.class_values.size() || q.most_likely < 0 ||
          q.most_likely >= static_cast<int>(q.p.size()))
        throw_file_error(path, "grasps[" + std::to_string(file.ids.size()) +
                                   "]: p and class must match class_values");
      file.ids.push_back(g.at("id").get<std::int64_t>());
      file.qualities.push_back(std::move(q));
    }
  } catch (const nlohmann::json::exception& e) {
    throw_file_error(path, std::string("not a complete graspscope.qualities/1 file: ") + e.what());
  }
  return file;
}

}  // namespace graspscope::exporting
