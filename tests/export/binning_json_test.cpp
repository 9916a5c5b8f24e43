// Binnings written as JSON and read back with read_metric_bins, in both forms it reads: a
// binning (`bins --json`) and an audit.json (the edges of its labels method, not another's);
// each method's classes_possible and warnings in audit.json; what is not a scorer's bins is an
// error naming the file.
#include "graspscope/export/binning_json.hpp"

#include <gtest/gtest.h>

#include <random>

#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npz.hpp"
#include "graspscope/export/audit_report.hpp"
#include "test_support.hpp"

namespace graspscope::exporting {
namespace {

namespace fs = std::filesystem;

// Robust-epsilon-like values: a fifth collisions (0), the rest gamma-distributed.
std::vector<double> metric_values(std::size_t n, unsigned seed) {
  std::mt19937_64 random(seed);
  std::gamma_distribution<double> gamma(1.5, 0.001);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> values(n);
  for (double& v : values) v = u(random) < 0.2 ? 0.0 : gamma(random);
  return values;
}

sessions::Binning binning_of(const std::vector<double>& values, sessions::BinMethod method) {
  sessions::BinOptions options;
  options.method = method;
  return sessions::bin_metric({values, {}}, options, "test");
}

TEST(BinningJson, BinningReadsBackWithItsEdges) {
  testing::ScratchDir dir;
  const std::vector<double> values = metric_values(2000, 3);
  for (sessions::BinMethod method :
       {sessions::BinMethod::kJenksNormalised, sessions::BinMethod::kPercentile}) {
    const sessions::Binning b = binning_of(values, method);
    write_json_file(dir / "bins.json", binning_json(b));
    EXPECT_EQ(read_metric_bins(dir / "bins.json").edges, b.edges) << bin_method_name(method);
    const nlohmann::json j = read_json_file(dir / "bins.json");
    EXPECT_EQ(j["method"], sessions::bin_method_name(method));
    EXPECT_EQ(j["classes"], b.classes);
    EXPECT_EQ(j["counts"].get<std::vector<std::size_t>>(), b.counts);
    EXPECT_EQ(j["class_values"].get<std::vector<double>>(), b.class_values);
  }
}

// A Dex-Net dataset in dir/dataset: two shards of robust_ferrari_canny, each the values of seed
// 10 + shard, passed through f.
template <typename Transform>
fs::path write_dataset(const fs::path& dir, Transform f) {
  const fs::path dataset = dir / "dataset";
  fs::create_directories(dataset / "tensors");
  for (int shard = 0; shard < 2; ++shard) {
    std::vector<float> metric;
    for (double v : metric_values(500, 10 + shard)) metric.push_back(static_cast<float>(f(v)));
    char name[64];
    std::snprintf(name, sizeof name, "robust_ferrari_canny_%05d.npz", shard);
    write_npz(dataset / "tensors" / name,
              {{"arr_0", make_npy(NpyType::kFloat32, {metric.size()}, metric.data())}});
  }
  return dataset;
}

TEST(BinningJson, AuditJsonReadsBackWithItsLabelsMethodsEdges) {
  testing::ScratchDir dir;
  const fs::path dataset = write_dataset(dir.path(), [](double v) { return v; });
  sessions::AuditOptions options;
  options.bootstraps = 1;
  options.bins.method = sessions::BinMethod::kLog;
  sessions::TensorDatasetReader reader(dataset);
  const sessions::AuditResult audit = sessions::audit_dataset(reader, options);
  write_json_file(dir / "audit.json", audit_json(audit, options, dataset));
  const std::vector<double> edges = read_metric_bins(dir / "audit.json").edges;
  EXPECT_EQ(edges, audit.method(sessions::BinMethod::kLog).binning.edges);
  EXPECT_NE(edges, audit.method(sessions::BinMethod::kJenksNormalised).binning.edges);
  const nlohmann::json j = read_json_file(dir / "audit.json");
  for (const auto& [name, method] : j["methods"].items()) {
    EXPECT_EQ(method["classes_possible"], method["classes"]) << name;
    EXPECT_TRUE(method["warnings"].empty()) << name;
  }
}

// A metric of three values (0, 0.001, 0.002) audited for 6 classes: each method's entry in
// audit.json says 3 classes are possible and warns; the threshold's two classes are filled.
TEST(BinningJson, AuditJsonSaysHowManyClassesEachMethodCanFill) {
  testing::ScratchDir dir;
  const fs::path dataset = write_dataset(dir.path(), [](double v) {
    return v == 0 ? 0.0 : v < 0.0015 ? 0.001 : 0.002;
  });
  sessions::AuditOptions options;
  options.bootstraps = 1;
  sessions::TensorDatasetReader reader(dataset);
  const nlohmann::json j = audit_json(sessions::audit_dataset(reader, options), options, dataset);
  for (const auto& [name, method] : j["methods"].items()) {
    const bool threshold = name == "threshold";
    EXPECT_EQ(method["classes_possible"], threshold ? 2 : 3) << name;
    EXPECT_EQ(method["warnings"].size(), threshold ? 0u : 1u) << name;
  }
}

TEST(BinningJson, WhatIsNotAScorersBinsNamesTheFile) {
  testing::ScratchDir dir;
  write_json_file(dir / "threshold.json",
                  binning_json(binning_of(metric_values(200, 5), sessions::BinMethod::kThreshold)));
  testing::expect_file_error([&] { read_metric_bins(dir / "threshold.json"); },
                             dir / "threshold.json", "a threshold makes two classes");
  write_json_file(dir / "other.json", {{"schema", "graspscope.results/1"}});
  testing::expect_file_error([&] { read_metric_bins(dir / "other.json"); }, dir / "other.json",
                             "holds no bin edges");
}

}  // namespace
}  // namespace graspscope::exporting
