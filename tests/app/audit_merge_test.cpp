// graspscope audit --shard I/N and audit merge end to end: for every N from 1 to past the number
// of shards (so that some parts are empty), the parts merged in a shuffled order give the
// single-process audit's files; the merged metric column, counts and label shards against numpy
// reading the dataset itself; and every kind of part that the merge refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <random>

#include "graspscope/core/npz.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::quoted;
using testing::run_graspscope;

constexpr int kShards = 6;

std::string shard_file(const std::string& field, int shard, int digits = 5) {
  char name[96];
  std::snprintf(name, sizeof name, "%s_%0*d.npz", field.c_str(), digits, shard);
  return name;
}

// kShards shards of 50 rows, with what makes the single-process audit's choices global: shard 1
// is damaged (its collision_free is not a zip); shards 4 and 5 hold the metric as float64 while
// 0, 2 and 3 hold float32, so a part of shards 4 .. 5 alone sees float64 as the majority, but the
// audit rejects them; shard 5's metric file is named with six digits (the damage names it);
// shard 0 holds non-finite metric values. Images are 8 x 8 depth crops for the shuffle check and
// the class samples.
void write_dataset(const fs::path& dir) {
  fs::create_directories(dir / "tensors");
  std::mt19937_64 random(7);
  std::gamma_distribution<double> gamma(1.5, 0.001);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t rows = 50;
  for (int s = 0; s < kShards; ++s) {
    std::vector<float> robust(rows), images(rows * 64);
    std::vector<double> robust64(rows);
    std::vector<std::uint32_t> free(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      free[i] = u(random) < 0.7;
      robust64[i] = free[i] ? gamma(random) : 0.0;
      robust[i] = static_cast<float>(robust64[i]);
      for (int p = 0; p < 64; ++p) images[i * 64 + p] = static_cast<float>(u(random));
    }
    if (s == 0) robust[3] = robust[17] = std::numeric_limits<float>::quiet_NaN();
    const fs::path t = dir / "tensors";
    const NpyArray metric = s >= 4 ? make_npy(NpyType::kFloat64, {rows}, robust64.data())
                                   : make_npy(NpyType::kFloat32, {rows}, robust.data());
    write_npz(t / shard_file("robust_ferrari_canny", s, s == 5 ? 6 : 5), {{"arr_0", metric}});
    write_npz(t / shard_file("depth_ims_tf_table", s),
              {{"arr_0", make_npy(NpyType::kFloat32, {rows, 8, 8, 1}, images.data())}});
    if (s == 1)
      testing::write_text(t / shard_file("collision_free", s), "not a zip");
    else
      write_npz(t / shard_file("collision_free", s),
                {{"arr_0", make_npy(NpyType::kUint32, {rows}, free.data())}});
  }
}

// The options both ways take; a few resamples keep the test short.
const std::string kOptions = " --bootstraps 3 --samples 3 --method jenks --seed 11";

std::vector<std::string> audit_parts(const fs::path& dataset, const fs::path& under, int n,
                                     const std::string& options = kOptions) {
  std::vector<std::string> parts;
  for (int i = 0; i < n; ++i) {
    const fs::path part = under / ("part" + std::to_string(i) + "of" + std::to_string(n));
    const auto r =
        run_graspscope("audit " + quoted(dataset) + options + " --shard " + std::to_string(i) +
                       "/" + std::to_string(n) + " --out " + quoted(part));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    parts.push_back(quoted(part));
  }
  return parts;
}

std::string joined(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& w : words) line += " " + w;
  return line;
}

nlohmann::json read_json(const fs::path& path) {
  return nlohmann::json::parse(testing::read_text(path));
}

TEST(AuditMerge, PartsOfAnyCountMergeIntoTheSingleProcessAudit) {
  testing::ScratchDir dir;
  write_dataset(dir / "ds");
  const auto single =
      run_graspscope("audit " + quoted(dir / "ds") + kOptions + " --out " + quoted(dir / "one"));
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const nlohmann::json expected = read_json(dir / "one/audit.json");
  // The dataset's traps are in effect: a read damage, two format damages, one named by its
  // six-digit file, non-finite values, shuffle check and class samples.
  ASSERT_EQ(expected["damaged"].size(), 3u);
  EXPECT_NE(expected["damaged"][2]["file"].get<std::string>().find("_000005.npz"),
            std::string::npos);
  EXPECT_EQ(expected["nonfinite"], 2);
  EXPECT_TRUE(expected["shuffle"]["measured"].get<bool>());
  ASSERT_TRUE(fs::exists(dir / "one/class_samples.png"));
  std::mt19937 random(2026);
  for (int n = 1; n <= kShards + 2; ++n) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const fs::path under = dir / ("parts_of_" + std::to_string(n));
    std::vector<std::string> parts = audit_parts(dir / "ds", under, n);
    std::shuffle(parts.begin(), parts.end(), random);
    const auto merged =
        run_graspscope("audit merge" + joined(parts) + " --out " + quoted(under / "merged"));
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    const nlohmann::json got = read_json(under / "merged/audit.json");
    ASSERT_EQ(got.size(), expected.size());
    for (const auto& [key, value] : expected.items()) EXPECT_EQ(got.at(key), value) << key;
    // The figures and the report are the same bytes; only the manifest's command differs.
    for (const char* file : {"audit.json", "report.html", "metric_histogram.png",
                             "method_edges.png", "class_counts.png", "class_samples.png"})
      EXPECT_TRUE(testing::read_text(under / "merged" / file) ==
                  testing::read_text(dir / "one" / file))
          << file;
    const nlohmann::json m1 = read_json(dir / "one/manifest.json");
    const nlohmann::json m2 = read_json(under / "merged/manifest.json");
    EXPECT_EQ(m2["artifacts"], m1["artifacts"]);
    EXPECT_EQ(m2["made_by"]["subcommand"], "audit merge");
  }
}

// numpy reads the dataset itself: the parts' metric columns, concatenated, are the metric of the
// shards read whole as they are stored (float64 kept exact); the merged counts are those of the
// good shards; label shards written by the merge are the merged edges applied to the metric.
TEST(AuditMerge, MergedColumnCountsAndLabelsMatchNumpy) {
  testing::ScratchDir dir;
  write_dataset(dir / "ds");
  const std::vector<std::string> parts = audit_parts(dir / "ds", dir.path(), 4);
  const auto merged = run_graspscope("audit merge" + joined(parts) + " --write-labels --out " +
                                     quoted(dir / "merged") + " --json");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  const auto check = testing::run_python(
      R"(
import sys, glob, json, numpy as np
t = sys.argv[1] + "/tensors/"
a = json.load(open(sys.argv[2]))
parts = sys.argv[3:]
files = {int(f.rsplit("_", 1)[1][:-4]): f for f in glob.glob(t + "robust_ferrari_canny_*.npz")}
metric = lambda s: np.load(files[s])["arr_0"]
column = np.concatenate([np.load(p + "/metric.npy").astype(np.float64) for p in parts])
read_whole = [0, 2, 3, 4, 5]
assert np.array_equal(column, np.concatenate([metric(s).astype(np.float64) for s in read_whole]), equal_nan=True)
good = [0, 2, 3]
m = np.concatenate([metric(s).astype(np.float64) for s in good])
c = np.concatenate([np.load(t + "collision_free_%05d.npz" % s)["arr_0"] for s in good]) == 0
finite = np.isfinite(m)
assert a["count"] == m.size and a["shards"] == 3, a
assert a["nonfinite"] == (~finite).sum()
assert a["collisions"] == (c & finite).sum()
assert a["positives"] == (~c & finite & (m > a["threshold"])).sum()
assert sorted(d["shard"] for d in a["damaged"]) == [1, 4, 5]
edges = np.array(a["methods"]["jenks"]["edges"])
with np.errstate(invalid="ignore"):
    want = np.where(~finite, -1, np.where(c, 0, 1 + np.digitize(m, edges)))
labels = np.concatenate([np.load(t + "binned_jenks_%05d.npz" % s)["arr_0"] for s in good])
assert labels.dtype == np.int32 and np.array_equal(labels, want)
print("ok")
)",
      quoted(dir / "ds") + " " + quoted(dir / "merged/audit.json") + joined(parts));
  EXPECT_EQ(check.out, "ok\n") << check.err;
}

// Each refusal exits 2 with one line naming the file (or for a missing part the dataset), and
// writes nothing.
TEST(AuditMerge, RefusesPartsThatDoNotMakeOneAudit) {
  testing::ScratchDir dir;
  write_dataset(dir / "ds");
  write_dataset(dir / "other");
  const std::vector<std::string> three = audit_parts(dir / "ds", dir / "three", 3);
  const std::vector<std::string> two = audit_parts(dir / "ds", dir / "two", 2);
  const std::vector<std::string> eight = audit_parts(dir / "ds", dir / "eight", 8);
  const std::vector<std::string> seeded =
      audit_parts(dir / "ds", dir / "seeded", 3, " --bootstraps 3 --samples 3 --method jenks");
  const std::vector<std::string> other = audit_parts(dir / "other", dir / "other_parts", 3);
  fs::create_directories(dir / "not_a_part");
  testing::write_text(dir / "not_a_part/part.json", "{}");
  const auto refuse = [&](const std::vector<std::string>& parts, const std::string& named,
                          const std::string& reason) {
    const auto r = run_graspscope("audit merge" + joined(parts) + " --out " + quoted(dir / "out"));
    EXPECT_EQ(r.exit_code, 2) << joined(parts);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  };
  refuse({three[0], three[1], seeded[2]}, "seeded/part2of3/part.json",
         "options.seed is 0 here, 11 in");
  refuse({three[0], three[1], other[2]}, "other_parts/part2of3/part.json", "another audit");
  refuse({three[0], three[2]}, (dir / "ds").string(), "shards 2 .. 3");
  refuse({three[0], three[1], three[2], three[1]}, "three/part1of3/part.json", "part 1/3 again");
  refuse({two[0], three[1], three[2]}, "three/part1of3/part.json", "overlap");
  // Parts of 8 over 6 shards: two are empty, and missing one is still a missing part.
  std::vector<std::string> seven(eight.begin(), eight.end());
  seven.erase(std::find_if(seven.begin(), seven.end(), [&](const std::string& p) {
    return p.find("part0of8") != std::string::npos;  // boundaries 0, 0, 1, ...: part 0 is empty
  }));
  refuse(seven, (dir / "ds").string(), "part 0/8 is missing");
  fs::remove(dir / "three/part2of3/manifest.json");
  refuse(three, "three/part2of3", "not a complete audit part: no manifest.json");
  refuse({three[0], quoted(dir / "not_a_part")}, "not_a_part", "no manifest.json");
  // --shard is checked, and a part takes neither --write-labels nor a missing --out.
  const std::vector<std::pair<std::string, bool>> bad = {
      {"3/3", true}, {"1", true}, {"0/2 --write-labels", true}, {"0/2", false}};
  for (const auto& [shard, out] : bad) {
    std::string arguments = "audit " + quoted(dir / "ds") + " --shard " + shard;
    if (out) arguments += " --out " + quoted(dir / "x");
    const auto r = run_graspscope(arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "x"));
  }
}

}  // namespace
}  // namespace graspscope
