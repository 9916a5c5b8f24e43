// Dataset audits on datasets written shard by shard in the test: exact field matching, counts
// against numpy, every kind of damage named and skipped (or an error with strict), non-finite
// values and the shuffle check.
#include "graspscope/sessions/dataset_audit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/npz.hpp"
#include "graspscope/core/parallel.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

namespace fs = std::filesystem;

std::string shard_file(const std::string& field, int shard) {
  char name[96];
  std::snprintf(name, sizeof name, "%s_%05d.npz", field.c_str(), shard);
  return name;
}

// A dataset of `shards` x `rows`: robust_ferrari_canny (30 % collisions), ferrari_canny (other
// values, to catch substring matching), collision_free, and 8 x 8 images that are either
// shuffled (independent) or hierarchical (a slow drift from one row to the next).
void write_dataset(const fs::path& dir, int shards, std::size_t rows, bool shuffled,
                   unsigned seed = 1) {
  fs::create_directories(dir / "tensors");
  std::mt19937_64 random(seed);
  std::gamma_distribution<double> gamma(1.5, 0.001);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int s = 0; s < shards; ++s) {
    std::vector<float> robust(rows), plain(rows), images(rows * 64);
    std::vector<std::uint32_t> free(rows);
    float level = static_cast<float>(u(random));
    for (std::size_t i = 0; i < rows; ++i) {
      free[i] = u(random) < 0.7;
      robust[i] = free[i] ? static_cast<float>(gamma(random)) : 0.0f;
      plain[i] = 0.5f;
      level = shuffled ? static_cast<float>(u(random)) : level + 0.001f;
      for (int p = 0; p < 64; ++p)
        images[i * 64 + p] = level + 0.01f * static_cast<float>(u(random));
    }
    const fs::path t = dir / "tensors";
    write_npz(t / shard_file("robust_ferrari_canny", s),
              {{"arr_0", make_npy(NpyType::kFloat32, {rows}, robust.data())}});
    write_npz(t / shard_file("ferrari_canny", s),
              {{"arr_0", make_npy(NpyType::kFloat32, {rows}, plain.data())}});
    write_npz(t / shard_file("collision_free", s),
              {{"arr_0", make_npy(NpyType::kUint32, {rows}, free.data())}});
    write_npz(t / shard_file("depth_ims_tf_table", s),
              {{"arr_0", make_npy(NpyType::kFloat32, {rows, 8, 8, 1}, images.data())}});
  }
}

AuditResult audit(const fs::path& dir, AuditOptions o = {}) {
  o.bootstraps = 2;
  TensorDatasetReader reader(dir);
  return audit_dataset(reader, o);
}

TEST(DatasetAudit, CountsMatchNumpyAndFieldsMatchExactly) {
  testing::ScratchDir dir;
  write_dataset(dir.path(), 3, 400, true);
  const AuditResult a = audit(dir.path());
  EXPECT_EQ(a.count, 1200u);
  EXPECT_EQ(a.shards.size(), 3u);
  EXPECT_TRUE(a.damaged.empty());
  EXPECT_TRUE(a.collision_flags);
  EXPECT_EQ(a.fields.size(), 4u);
  EXPECT_EQ(a.fields.at("depth_ims_tf_table").datapoint_shape, (std::vector<std::size_t>{8, 8, 1}));
  EXPECT_NE(a.metric[0], 0.5);         // robust_ferrari_canny, not ferrari_canny
  EXPECT_TRUE(a.metric.is_float32());  // as the shards hold it: half the memory of doubles
  const auto r = testing::run_python(R"(
import sys, glob, numpy as np
d = sys.argv[1] + "/tensors/"
m = np.concatenate([np.load(f)["arr_0"] for f in sorted(glob.glob(d + "robust_ferrari_canny_*.npz"))])
c = np.concatenate([np.load(f)["arr_0"] for f in sorted(glob.glob(d + "collision_free_*.npz"))])
print(int((c == 0).sum()), int(((c != 0) & (m > 0.002)).sum()))
)",
                                     testing::shell_quote(dir.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, std::to_string(a.collisions) + " " + std::to_string(a.positives) + "\n");
  EXPECT_EQ(a.methods.size(), all_bin_methods().size());
  EXPECT_FALSE(a.shuffle.flagged);
  EXPECT_NEAR(a.shuffle.ratio, 1.0, 0.1);
  ASSERT_EQ(a.samples.size(), 6u);
  EXPECT_EQ(a.samples[0].images.size(), 8u);
  EXPECT_EQ(a.samples[0].images[0].rows, 8);
}

TEST(DatasetAudit, DamageIsNamedSkippedAndCounted) {
  testing::ScratchDir dir;
  write_dataset(dir.path(), 7, 100, true);
  const fs::path t = dir / "tensors";
  // 1: truncated; 2: not a zip; 3: a field missing; 4: another dtype; 5: a byte flipped.
  const std::string bytes = read_file(t / shard_file("depth_ims_tf_table", 1));
  write_file_atomically(t / shard_file("depth_ims_tf_table", 1), bytes.substr(0, bytes.size() / 2));
  testing::write_text(t / shard_file("robust_ferrari_canny", 2), "not a zip");
  // 5: one byte of the compressed images flipped (inflated by libdeflate: the CRC or the
  // stream catches it).
  std::string flipped = read_file(t / shard_file("depth_ims_tf_table", 5));
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5a);
  write_file_atomically(t / shard_file("depth_ims_tf_table", 5), flipped);
  fs::remove(t / shard_file("collision_free", 3));
  const std::vector<double> wide(100, 0.001);
  write_npz(t / shard_file("ferrari_canny", 4),
            {{"arr_0", make_npy(NpyType::kFloat64, {100}, wide.data())}});
  const AuditResult a = audit(dir.path());
  EXPECT_EQ(a.count, 200u);
  ASSERT_EQ(a.damaged.size(), 5u);
  std::map<int, std::string> reasons;
  for (const auto& d : a.damaged) reasons[d.shard] = d.file.filename().string() + ": " + d.reason;
  EXPECT_NE(reasons[1].find("depth_ims_tf_table_00001.npz"), std::string::npos) << reasons[1];
  EXPECT_NE(reasons[2].find("robust_ferrari_canny_00002.npz"), std::string::npos) << reasons[2];
  EXPECT_NE(reasons[2].find("not"), std::string::npos) << reasons[2];
  EXPECT_NE(reasons[3].find("missing, while other fields have shard 3"), std::string::npos)
      << reasons[3];
  EXPECT_NE(reasons[4].find("<f8"), std::string::npos) << reasons[4];
  EXPECT_NE(reasons[4].find("<f4"), std::string::npos) << reasons[4];
  EXPECT_NE(reasons[5].find("depth_ims_tf_table_00005.npz: member arr_0.npy is corrupt"),
            std::string::npos)
      << reasons[5];
  AuditOptions strict;
  strict.strict = true;
  EXPECT_THROW(audit(dir.path(), strict), Error);
}

// The pool of readers feeds the checks in shard order: one thread and several give the same
// audit, damage included, in the same order.
TEST(DatasetAudit, OneThreadAndSeveralGiveTheSameAudit) {
  testing::ScratchDir dir;
  write_dataset(dir.path(), 23, 50, true);
  const fs::path t = dir / "tensors";
  testing::write_text(t / shard_file("robust_ferrari_canny", 5), "not a zip");
  const std::vector<double> wide(50, 0.001);
  write_npz(t / shard_file("ferrari_canny", 17),
            {{"arr_0", make_npy(NpyType::kFloat64, {50}, wide.data())}});
  set_thread_count(1);
  const AuditResult one = audit(dir.path());
  set_thread_count(3);
  const AuditResult three = audit(dir.path());
  set_thread_count(0);
  EXPECT_EQ(one.count, 21u * 50);
  EXPECT_EQ(one.count, three.count);
  EXPECT_EQ(one.shards, three.shards);
  EXPECT_EQ(one.metric, three.metric);
  EXPECT_EQ(one.collided, three.collided);
  ASSERT_EQ(one.damaged.size(), 2u);
  ASSERT_EQ(three.damaged.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(one.damaged[i].shard, three.damaged[i].shard);
    EXPECT_EQ(one.damaged[i].file, three.damaged[i].file);
    EXPECT_EQ(one.damaged[i].reason, three.damaged[i].reason);
  }
  EXPECT_EQ(one.damaged[0].shard, 5);
  EXPECT_EQ(one.damaged[1].shard, 17);
  EXPECT_EQ(one.shuffle.ratio, three.shuffle.ratio);
  EXPECT_EQ(one.methods[2].binning.edges, three.methods[2].binning.edges);
  EXPECT_EQ(one.methods[2].stability.label_change, three.methods[2].stability.label_change);
}

// The passes over the parts of any split, appended in shard order, finish into the audit of the
// whole: formats judged over every part (shards 6 and 7 hold a float64 metric, the majority
// within the last part of 3), damage at reading (shard 2), samples and shuffle sums.
TEST(DatasetAudit, PassesOverPartsFinishIntoTheWholeAudit) {
  testing::ScratchDir dir;
  write_dataset(dir.path(), 8, 40, true);
  const fs::path t = dir / "tensors";
  testing::write_text(t / shard_file("collision_free", 2), "not a zip");
  const std::vector<double> wide(40, 0.001);
  for (int s : {6, 7})
    write_npz(t / shard_file("robust_ferrari_canny", s),
              {{"arr_0", make_npy(NpyType::kFloat64, {40}, wide.data())}});
  AuditOptions o;
  o.bootstraps = 2;
  o.samples_per_class = 3;
  TensorDatasetReader reader(dir.path());
  const AuditResult whole = audit_dataset(reader, o);
  ASSERT_EQ(whole.damaged.size(), 3u);
  for (std::size_t n = 1; n <= 10; ++n) {
    SCOPED_TRACE("N = " + std::to_string(n));
    AuditPass pass = read_audit_pass(reader, o, Shard{0, n});
    for (std::size_t i = 1; i < n; ++i) pass.append(read_audit_pass(reader, o, Shard{i, n}));
    const AuditResult a = finish_audit(std::move(pass), o, &reader);
    EXPECT_EQ(a.count, whole.count);
    EXPECT_EQ(a.shards, whole.shards);
    EXPECT_EQ(a.metric, whole.metric);
    EXPECT_EQ(a.collided, whole.collided);
    EXPECT_EQ(a.collisions, whole.collisions);
    EXPECT_EQ(a.positives, whole.positives);
    ASSERT_EQ(a.damaged.size(), whole.damaged.size());
    for (std::size_t d = 0; d < a.damaged.size(); ++d) {
      EXPECT_EQ(a.damaged[d].shard, whole.damaged[d].shard);
      EXPECT_EQ(a.damaged[d].file, whole.damaged[d].file);
      EXPECT_EQ(a.damaged[d].reason, whole.damaged[d].reason);
    }
    ASSERT_EQ(a.fields.size(), whole.fields.size());
    for (const auto& [name, f] : whole.fields) {
      EXPECT_EQ(a.fields.at(name).type, f.type) << name;
      EXPECT_EQ(a.fields.at(name).shards, f.shards) << name;
    }
    EXPECT_EQ(a.shuffle.consecutive, whole.shuffle.consecutive);
    EXPECT_EQ(a.shuffle.random, whole.shuffle.random);
    ASSERT_EQ(a.methods.size(), whole.methods.size());
    for (std::size_t m = 0; m < a.methods.size(); ++m) {
      EXPECT_EQ(a.methods[m].binning.edges, whole.methods[m].binning.edges);
      EXPECT_EQ(a.methods[m].stability.label_change, whole.methods[m].stability.label_change);
    }
    ASSERT_EQ(a.samples.size(), whole.samples.size());
    for (std::size_t c = 0; c < a.samples.size(); ++c) {
      EXPECT_EQ(a.samples[c].rows, whole.samples[c].rows);
      ASSERT_EQ(a.samples[c].images.size(), whole.samples[c].images.size());
      for (std::size_t k = 0; k < a.samples[c].images.size(); ++k)
        EXPECT_EQ(cv::norm(a.samples[c].images[k], whole.samples[c].images[k], cv::NORM_INF), 0);
    }
  }
}

TEST(DatasetAudit, FieldsReadOnlyTheNamedOnesWithTheMetricAndCollisions) {
  testing::ScratchDir dir;
  write_dataset(dir.path(), 4, 60, true);
  // A damaged image file is not read, so not found, when the images are skipped.
  testing::write_text(dir / "tensors" / shard_file("depth_ims_tf_table", 2), "not a zip");
  AuditOptions o;
  o.fields = {"robust_ferrari_canny"};
  const AuditResult a = audit(dir.path(), o);
  EXPECT_EQ(a.count, 240u);
  EXPECT_TRUE(a.damaged.empty());
  std::vector<std::string> read;
  for (const auto& [field, report] : a.fields) read.push_back(field);
  EXPECT_EQ(read, (std::vector<std::string>{"collision_free", "robust_ferrari_canny"}));
  EXPECT_FALSE(a.shuffle.measured);
  EXPECT_TRUE(a.samples.empty());
  // The same metric column and labels as the whole audit's (without the damaged shard).
  fs::remove(dir / "tensors" / shard_file("depth_ims_tf_table", 2));
  write_dataset(dir / "whole", 4, 60, true);
  const AuditResult whole = audit(dir / "whole");
  EXPECT_EQ(whole.metric, audit(dir / "whole", o).metric);
  EXPECT_EQ(whole.count, 240u);
  // Every field's files must still be there (shard 2's images are gone now, shard 1's
  // ferrari_canny too), and a field asked for must exist.
  fs::remove(dir / "tensors" / shard_file("ferrari_canny", 1));
  const AuditResult missing = audit(dir.path(), o);
  ASSERT_EQ(missing.damaged.size(), 2u);
  EXPECT_EQ(missing.damaged[0].shard, 1);
  EXPECT_EQ(missing.damaged[1].shard, 2);
  EXPECT_EQ(missing.count, 120u);
  o.fields = {"no_such_field"};
  EXPECT_THROW(audit(dir.path(), o), Error);
}

TEST(DatasetAudit, ShardNumbersWrittenWithMoreDigitsAreRead) {
  testing::ScratchDir dir;
  write_dataset(dir.path(), 3, 40, true);
  const fs::path t = dir / "tensors";
  for (const char* field :
       {"robust_ferrari_canny", "ferrari_canny", "collision_free", "depth_ims_tf_table"}) {
    fs::rename(t / shard_file(field, 2), t / (std::string(field) + "_000002.npz"));
  }
  const AuditResult a = audit(dir.path());
  EXPECT_EQ(a.count, 120u);
  EXPECT_TRUE(a.damaged.empty());
  TensorDatasetReader reader(dir.path());
  ASSERT_EQ(reader.shards().size(), 3u);
  EXPECT_EQ(reader.file(reader.shards()[2], "collision_free").filename(),
            "collision_free_000002.npz");
  EXPECT_EQ(reader.file(reader.shards()[1], "collision_free").filename(),
            "collision_free_00001.npz");
}

TEST(DatasetAudit, NonFiniteMetricsAreCountedAndMissingMetricIsAnError) {
  testing::ScratchDir dir;
  write_dataset(dir.path(), 2, 50, true);
  std::vector<float> m(50, 0.001f);
  m[3] = NAN;
  m[9] = INFINITY;
  write_npz(dir / "tensors" / shard_file("robust_ferrari_canny", 1),
            {{"arr_0", make_npy(NpyType::kFloat32, {50}, m.data())}});
  EXPECT_EQ(audit(dir.path()).nonfinite, 2u);
  AuditOptions other;
  other.metric = "ferrari";  // a substring of two fields, the name of none
  try {
    audit(dir.path(), other);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no field 'ferrari'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TensorDatasetReader(dir / "tensors"), Error);  // no tensors/ inside
}

TEST(DatasetAudit, UnshuffledDataIsFlagged) {
  testing::ScratchDir dir;
  write_dataset(dir.path(), 2, 300, false);
  const AuditResult a = audit(dir.path());
  EXPECT_TRUE(a.shuffle.flagged);
  EXPECT_LT(a.shuffle.ratio, 0.5);
}

}  // namespace
}  // namespace graspscope::sessions
