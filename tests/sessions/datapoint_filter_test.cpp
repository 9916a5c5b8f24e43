// The viewer's filter expressions over a dataset's scalar fields, checked against the same
// predicate written in C++.
#include "graspscope/sessions/datapoint_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

const std::vector<float> kMetric = {0.0f, 0.001f, 0.003f, 0.01f, NAN, 0.002f};
const std::vector<float> kFree = {0, 1, 1, 0, 1, 1};

std::vector<std::uint8_t> run(const std::string& expression) {
  const DatapointFilter filter(expression);
  std::map<std::string, std::span<const float>> columns;
  for (const std::string& f : filter.fields())
    columns[f] = f == "metric" ? std::span<const float>(kMetric) : std::span<const float>(kFree);
  return filter.evaluate(columns);
}

std::vector<std::uint8_t> expected(const std::function<bool(float, float)>& predicate) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < kMetric.size(); ++i) out.push_back(predicate(kMetric[i], kFree[i]));
  return out;
}

TEST(DatapointFilter, ComparesAndJoinsAsWritten) {
  EXPECT_EQ(run("metric > 0.002"), expected([](float m, float) { return m > 0.002f; }));
  EXPECT_EQ(run("0.002 < metric"), run("metric > 0.002"));
  EXPECT_EQ(run("metric >= 0.002 and free == 1"),
            expected([](float m, float f) { return m >= 0.002f && f == 1; }));
  // and binds tighter than or
  EXPECT_EQ(run("free == 0 or metric > 0.0025 and free == 1"),
            expected([](float m, float f) { return f == 0 || (m > 0.0025f && f == 1); }));
  EXPECT_EQ(run("(free == 0 or metric > 0.0025) and free == 1"),
            expected([](float m, float f) { return (f == 0 || m > 0.0025f) && f == 1; }));
  EXPECT_EQ(run("not metric <= 1e-3"), expected([](float m, float) { return !(m <= 1e-3f); }));
  EXPECT_EQ(run("metric != 0"), expected([](float m, float) { return m != 0; }));
  const DatapointFilter both("metric > 0 and free == 1 or metric < 1");
  EXPECT_EQ(both.fields(), (std::vector<std::string>{"free", "metric"}));
}

TEST(DatapointFilter, NanFailsEveryComparisonButNotEqual) {
  EXPECT_EQ(run("metric > -1")[4], 0);
  EXPECT_EQ(run("metric <= 1")[4], 0);
  EXPECT_EQ(run("metric != 5")[4], 1);
}

TEST(DatapointFilter, SyntaxErrorsSayWhatWasExpectedWhere) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"metric >", "expected a finite number at character 9, found the end"},
      {"metric > 1 and", "expected a field name"},
      {"metric = 1", "expected one of < <= > >= == !="},
      {"(metric > 1", "expected ')'"},
      {"metric > 1e999", "expected a finite number"},
      {"metric > 1 free < 2", "expected 'and', 'or' or the end"},
      {"metric > 1; rm", "expected a field, a number"},
      {"", "expected a field name"},
  };
  for (const auto& [text, says] : cases) {
    try {
      DatapointFilter filter(text);
      ADD_FAILURE() << text << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << text << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace graspscope::sessions
