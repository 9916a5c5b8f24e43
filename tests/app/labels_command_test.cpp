// `graspscope labels`: labels imported from a CSV, exported in each format and read back with
// numpy, and their agreement with a threshold binning and between users, checked against counts
// and scikit-learn.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::quoted;
using testing::run_graspscope;

// Two shards of 50 datapoints, metric i / 100, no collision field; ana labels 0..9 with
// "1" when i >= 5 else "0", ben labels 0..4 as ana does but datapoint 3 as "1".
class LabelsCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto made = testing::run_python(
        "import sys, os, numpy as np\n"
        "os.makedirs(sys.argv[1] + '/tensors')\n"
        "for s in range(2):\n"
        "    np.savez_compressed(sys.argv[1] + '/tensors/robust_ferrari_canny_%05d.npz' % s,"
        " (np.arange(50) + 50 * s).astype(np.float32) / 100 + 0.001)\n",
        quoted(dataset));
    ASSERT_EQ(made.exit_code, 0) << made.err;
    std::string csv = "id,label,user\n";
    for (int i = 0; i < 10; ++i) csv += std::to_string(i) + "," + (i >= 5 ? "1" : "0") + ",ana\n";
    for (int i = 0; i < 5; ++i) csv += std::to_string(i) + "," + (i == 3 ? "1" : "0") + ",ben\n";
    testing::write_text(dir / "labels.csv", csv);
    const auto imported =
        run_graspscope("labels import " + quoted(dir / "labels.csv") + " --store " + quoted(store) +
                       " --dataset " + quoted(dataset));
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
    EXPECT_EQ(imported.out, "15 labels imported into " + store.string() + "\n");
  }
  testing::ScratchDir dir;
  std::filesystem::path dataset = dir / "dataset", store = dir / "labels.sqlite";
};

TEST_F(LabelsCommand, ABadImportRowAddsNothing) {
  testing::write_text(dir / "bad.csv", "id,label\n1,2\n100,1\n");
  const auto bad = run_graspscope("labels import " + quoted(dir / "bad.csv") + " --store " +
                                  quoted(store) + " --dataset " + quoted(dataset));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "graspscope: error: " + (dir / "bad.csv").string() +
                         ": line 3: id 100 is past the dataset's 100 datapoints\n");
  testing::write_text(dir / "bad.csv", "id,label\n1,excellent\n");
  EXPECT_EQ(run_graspscope("labels import " + quoted(dir / "bad.csv") + " --store " +
                           quoted(store) + " --dataset " + quoted(dataset))
                .exit_code,
            2);
  const auto count = testing::run_python(
      "import sqlite3, sys\nprint(sqlite3.connect(sys.argv[1]).execute('SELECT count(*) FROM "
      "events').fetchone()[0])\n",
      quoted(store));
  EXPECT_EQ(count.out, "15\n");
  testing::write_text(dir / "not_a_store.sqlite", "hello");
  const auto refused = run_graspscope("labels export " + quoted(dir / "not_a_store.sqlite") +
                                      " --out " + quoted(dir / "x"));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("not a graspscope label store"), std::string::npos) << refused.err;
  EXPECT_EQ(testing::read_text(dir / "not_a_store.sqlite"), "hello");
}

TEST_F(LabelsCommand, ExportsEveryFormatNumpyReads) {
  const auto ambiguous =
      run_graspscope("labels export " + quoted(store) + " --out " + quoted(dir / "x"));
  EXPECT_EQ(ambiguous.exit_code, 2);
  EXPECT_NE(ambiguous.err.find("2 users"), std::string::npos) << ambiguous.err;
  ASSERT_EQ(run_graspscope("labels export " + quoted(store) + " --user ana --format npy --out " +
                           quoted(dir / "npy"))
                .exit_code,
            0);
  ASSERT_EQ(run_graspscope("labels export " + quoted(store) + " --user ana --format csv --out " +
                           quoted(dir / "csv"))
                .exit_code,
            0);
  const auto tensor =
      run_graspscope("labels export " + quoted(store) +
                     " --consensus majority --format tensor --out " + quoted(dir / "unused"));
  ASSERT_EQ(tensor.exit_code, 0) << tensor.err;
  EXPECT_NE(tensor.err.find("1 targets have no majority"), std::string::npos) << tensor.err;
  const auto check = testing::run_python(R"(
import sys, json, csv, numpy as np
d, ds = sys.argv[1], sys.argv[2]
v, ids = np.load(d + "/npy/labels.npy"), np.load(d + "/npy/ids.npy")
order = np.lexsort((ids[:, 1], ids[:, 0]))
assert v[order].tolist() == [0] * 5 + [1] * 5 and ids[order].tolist() == [[0, i] for i in range(10)], (v, ids)
rows = list(csv.DictReader(open(d + "/csv/labels.csv")))
assert sorted(int(r["index"]) for r in rows) == list(range(10)) and {r["user"] for r in rows} == {"ana"}
shard0 = np.load(ds + "/tensors/human_majority_00000.npz")["arr_0"]
shard1 = np.load(ds + "/tensors/human_majority_00001.npz")["arr_0"]
expected = [0, 0, 0, -1, 0, 1, 1, 1, 1, 1] + [-1] * 40
assert shard0.dtype == np.int32 and shard0.tolist() == expected, shard0
assert shard1.tolist() == [-1] * 50
config = json.load(open(ds + "/config.json"))
assert config["fields"]["human_majority"]["dtype"] == "int32" and config["num_datapoints"] == 100
print("ok")
)",
                                         quoted(dir.path()) + " " + quoted(dataset));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

TEST_F(LabelsCommand, AgreementWithAThresholdAndBetweenUsers) {
  // threshold 0.05: metric i / 100 + 0.001 > 0.05 from i = 5 on, so ana's labels are the bins'
  // exactly and ben's datapoint 3 is the one disagreement.
  const auto ana = run_graspscope("labels agree " + quoted(store) +
                                  " --user ana --against "
                                  "bins:threshold --threshold 0.05 --dataset " +
                                  quoted(dataset) + " --json");
  ASSERT_EQ(ana.exit_code, 0) << ana.err;
  const nlohmann::json a = nlohmann::json::parse(ana.out);
  EXPECT_EQ(a.at("matrix"), nlohmann::json::parse("[[5, 0], [0, 5]]"));
  EXPECT_DOUBLE_EQ(a.at("accuracy"), 1.0);
  const auto ben = run_graspscope("labels agree " + quoted(store) +
                                  " --user ben --against "
                                  "bins:threshold --threshold 0.05 --dataset " +
                                  quoted(dataset) + " --json --out " + quoted(dir / "agree"));
  ASSERT_EQ(ben.exit_code, 0) << ben.err;
  const nlohmann::json b = nlohmann::json::parse(ben.out);
  EXPECT_EQ(b.at("matrix"), nlohmann::json::parse("[[4, 0], [1, 0]]"));  // truth 1, bins 0
  EXPECT_TRUE(std::filesystem::exists(dir / "agree/report.html"));
  EXPECT_TRUE(std::filesystem::exists(dir / "agree/confusion.png"));
  const auto users = run_graspscope("labels agree " + quoted(store) + " --between-users --json");
  ASSERT_EQ(users.exit_code, 0) << users.err;
  const nlohmann::json u = nlohmann::json::parse(users.out);
  const auto sklearn = testing::run_python(
      "from sklearn.metrics import cohen_kappa_score\n"
      "print('%.12f' % cohen_kappa_score([0, 0, 0, 0, 0], [0, 0, 0, 1, 0]))\n");
  EXPECT_EQ(u.at("pairs").at(0).at("items"), 5);
  // ana's five are all 0: chance agreement is 0.8 x 1 = 0.8, observed 0.8 -> kappa 0.
  EXPECT_NEAR(u.at("pairs").at(0).at("cohen_kappa").get<double>(), std::stod(sklearn.out), 1e-12);
  EXPECT_EQ(u.at("items_all_labelled"), 5);
}

}  // namespace
}  // namespace graspscope
