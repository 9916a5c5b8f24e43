#include "graspscope/export/qualities_file.hpp"

#include <gtest/gtest.h>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "test_support.hpp"

namespace graspscope::exporting {
namespace {

sessions::GraspScore score_of(std::vector<double> p) {
  sessions::GraspScore s;
  s.quality = sessions::quality_from_distribution(std::move(p), "test");
  return s;
}

TEST(QualitiesFile, WrittenAndReadBackWithItsSummary) {
  const testing::ScratchDir dir;
  const std::vector<std::int64_t> ids = {4, 9, 2};
  std::vector<sessions::GraspScore> scores = {score_of({0.7, 0.2, 0.1}), score_of({0, 0, 1}),
                                              score_of({0.1, 0.5, 0.4})};
  scores[1].analytic = sessions::AnalyticScore{};
  scores[1].analytic->epsilon = 0.0021;
  Manifest manifest("score", nlohmann::json::object(), 0);
  const QualitySummary summary =
      write_qualities_file(ids, scores, {{"kind", "predictions"}}, {"mug"}, dir.path(), manifest);
  // Class values of three classes are 0, 0.5, 1; E = sum p_k z_k.
  EXPECT_NEAR(summary.mean_expected_quality, (0.2 + 1.0 + 0.65) / 3, 1e-12);
  EXPECT_EQ(summary.most_likely_counts, (std::vector<std::size_t>{1, 1, 1}));
  const QualitiesFile back = read_qualities_file(dir / "qualities.json");
  EXPECT_EQ(back.ids, ids);
  EXPECT_EQ(back.class_values, (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(back.scorer["kind"], "predictions");
  ASSERT_EQ(back.qualities.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.qualities[i].p, scores[i].quality.p);
    EXPECT_EQ(back.qualities[i].expected, scores[i].quality.expected);
    EXPECT_EQ(back.qualities[i].most_likely, scores[i].quality.most_likely);
  }
  const nlohmann::json j = read_json_file(dir / "qualities.json");
  EXPECT_EQ(j["grasps"][1]["analytic"]["epsilon"], 0.0021);
  EXPECT_FALSE(j["grasps"][0].contains("analytic"));
}

TEST(QualitiesFile, AClassBeyondTheValuesIsAnError) {
  const testing::ScratchDir dir;
  Manifest manifest("score", nlohmann::json::object(), 0);
  write_qualities_file({0}, {score_of({0.5, 0.5})}, {{"kind", "predictions"}}, {}, dir.path(),
                       manifest);
  nlohmann::json j = read_json_file(dir / "qualities.json");
  j["grasps"][0]["class"] = 2;
  write_json_file(dir / "qualities.json", j);
  testing::expect_file_error([&] { read_qualities_file(dir / "qualities.json"); },
                             dir / "qualities.json", "p and class must match class_values");
  write_json_file(dir / "qualities.json", {{"schema", "graspscope.grasps/1"}});
  EXPECT_THROW(read_qualities_file(dir / "qualities.json"), Error);
}

}  // namespace
}  // namespace graspscope::exporting
