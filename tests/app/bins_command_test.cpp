// graspscope bins end to end: metrics written by numpy in .npy and .csv, labels read back and
// checked against numpy.digitize on the printed edges, collision flags, more classes than
// distinct values (the warning and numpy's count of what is possible), and bad files.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::run_graspscope;

class BinsCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto r = testing::run_python(R"(
import sys, numpy as np
rng = np.random.default_rng(4)
x = rng.gamma(1.5, 0.001, 3000)
x[rng.random(3000) < 0.4] = 0
x[[5, 17]] = np.nan
np.save(sys.argv[1] + "/metric.npy", x.astype(np.float32))
np.savetxt(sys.argv[1] + "/metric.csv", np.c_[np.arange(3000), x], delimiter=",",
           header="id,robust_ferrari_canny", comments="")
np.save(sys.argv[1] + "/free.npy", (rng.random(3000) < 0.9).astype(np.uint32))
)",
                                       quoted(dir_.path()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  nlohmann::json bins(const std::string& arguments) {
    const auto r = run_graspscope("bins " + arguments + " --json");
    EXPECT_EQ(r.exit_code, 0) << arguments << "\n" << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
  testing::ScratchDir dir_;
};

TEST_F(BinsCommand, LabelsFollowTheEdgesForEveryMethod) {
  for (const char* method : {"percentile", "log", "jenks", "jenks-normalised", "threshold"}) {
    const fs::path labels = dir_ / (std::string(method) + ".npy");
    const auto report = bins(quoted(dir_ / "metric.npy") + " --method " + method +
                             " --labels-out " + quoted(labels));
    ASSERT_FALSE(report.is_null());
    EXPECT_EQ(report["method"], method);
    EXPECT_EQ(report["nonfinite"], 2);
    EXPECT_EQ(report["classes_possible"], report["classes"]);  // thousands of distinct values
    EXPECT_TRUE(report["warnings"].empty()) << report["warnings"];
    testing::write_text(dir_ / "report.json", report.dump());
    const auto check = testing::run_python(
        R"(
import sys, json, numpy as np
x = np.load(sys.argv[1]).astype(np.float64)
labels = np.load(sys.argv[2])
r = json.load(open(sys.argv[3]))
edges = np.array(r["edges"])
assert labels.dtype == np.int32 and labels.shape == x.shape
ok = np.isfinite(x)
assert (labels[~ok] == -1).all()
if r["method"] == "threshold":
    expected = (x[ok] > edges[0]).astype(int)
else:
    expected = np.where(x[ok] == 0, 0, 1 + np.digitize(x[ok], edges))
assert (labels[ok] == expected).all()
assert np.array_equal(np.bincount(labels[ok], minlength=r["classes"]), r["counts"])
for c in range(r["classes"]):
    if r["counts"][c]:
        assert abs(x[ok][labels[ok] == c].mean() - r["means"][c]) < 1e-9
print("ok")
)",
        quoted(dir_ / "metric.npy") + " " + quoted(labels) + " " + quoted(dir_ / "report.json"));
    EXPECT_EQ(check.out, "ok\n") << method << ": " << check.err;
  }
}

TEST_F(BinsCommand, CsvColumnsAndCollisionFlags) {
  const auto npy = bins(quoted(dir_ / "metric.npy") + " --method jenks");
  const auto csv = bins(quoted(dir_ / "metric.csv") + " --key robust_ferrari_canny --method jenks");
  ASSERT_EQ(npy["counts"], csv["counts"]);  // float32 against text: the same classes
  const auto flagged = bins(quoted(dir_ / "metric.npy") + " --method percentile --collision-free " +
                            quoted(dir_ / "free.npy"));
  const auto r = testing::run_python(R"(
import sys, numpy as np
free = np.load(sys.argv[1]); x = np.load(sys.argv[2])
print(int(((free == 0) & np.isfinite(x)).sum()))
)",
                                     quoted(dir_ / "free.npy") + " " + quoted(dir_ / "metric.npy"));
  EXPECT_EQ(flagged["counts"][0].get<int>(), std::stoi(r.out));  // the flags decide class 0
  const auto stability = bins(quoted(dir_ / "metric.npy") + " --stability --bootstraps 3");
  EXPECT_EQ(stability["stability"]["bootstraps"], 3);
  EXPECT_GE(stability["stability"]["label_change"].get<double>(), 0.0);
}

// Three distinct values (0 the collisions) asked for 6 classes: every method but the threshold
// (whose 2 classes they fill) warns on stderr and in "warnings", and classes_possible is numpy's
// count of distinct values; the command still succeeds.
TEST_F(BinsCommand, MoreClassesThanDistinctValuesWarnWithTheClassesPossible) {
  const auto made = testing::run_python(R"(
import sys, numpy as np
rng = np.random.default_rng(8)
x = rng.choice([0.0, 0.0015, 0.004], 400)
x[3] = np.nan
np.save(sys.argv[1] + "/three.npy", x)
f = x[np.isfinite(x)]
print(len(np.unique(f)), 1 + len(np.unique(f[f != 0])), min(2, len(np.unique(f))))
)",
                                        quoted(dir_.path()));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  int distinct = 0, binned = 0, threshold = 0;
  ASSERT_EQ(std::sscanf(made.out.c_str(), "%d %d %d", &distinct, &binned, &threshold), 3);
  EXPECT_EQ(distinct, 3);
  EXPECT_EQ(binned, 3);
  for (const std::string method : {"percentile", "log", "jenks", "jenks-normalised", "threshold"}) {
    const auto r = run_graspscope("bins " + quoted(dir_ / "three.npy") + " --classes 6 --method " +
                                  method + " --json");
    ASSERT_EQ(r.exit_code, 0) << method << ": " << r.err;
    const nlohmann::json report = nlohmann::json::parse(r.out);
    if (method == "threshold") {
      EXPECT_EQ(report["classes_possible"], threshold);
      EXPECT_TRUE(report["warnings"].empty()) << report["warnings"];
      EXPECT_EQ(r.err, "");
      continue;
    }
    EXPECT_EQ(report["classes"], 6) << method;
    EXPECT_EQ(report["classes_possible"], binned) << method;
    ASSERT_EQ(report["warnings"].size(), 1u) << method;
    EXPECT_EQ(r.err, "graspscope: warning: " + report["warnings"][0].get<std::string>() + "\n");
    EXPECT_NE(r.err.find("6 classes"), std::string::npos) << r.err;
  }
}

TEST_F(BinsCommand, BadFilesAreOneLineErrors) {
  testing::write_text(dir_ / "bad.csv", "robust_ferrari_canny\n0.001\nabc\n");
  const auto bad = run_graspscope("bins " + quoted(dir_ / "bad.csv"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find((dir_ / "bad.csv").string()), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("abc"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  testing::write_text(dir_ / "short.csv", "f\n1\n0\n");
  const auto mismatch = run_graspscope("bins " + quoted(dir_ / "metric.npy") +
                                       " --collision-free " + quoted(dir_ / "short.csv"));
  EXPECT_EQ(mismatch.exit_code, 2);
  EXPECT_NE(mismatch.err.find("has 2 values"), std::string::npos) << mismatch.err;
  EXPECT_EQ(run_graspscope("bins " + quoted(dir_ / "none.npy")).exit_code, 2);
  EXPECT_EQ(run_graspscope("bins " + quoted(dir_ / "metric.npy") + " --method kmeans").exit_code,
            2);
}

}  // namespace
}  // namespace graspscope
