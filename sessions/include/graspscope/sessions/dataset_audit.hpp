// Auditing a Dex-Net tensor dataset before training on it (thesis 3.3.2, 4.2, 4.4): read every
// shard of every field (or of the fields asked for) once, on all cores (a pool of readers
// feeding the checks in shard order, so results do not depend on the number of threads, and a
// few shards in memory at a time; each shard then costs some 60 bytes besides its metric
// values, kept as float32 where the shards hold them so: 5 bytes a datapoint with its collision
// flag); report the fields, the damage, the collisions, positives and non-finite metric values; bin
// the metric with every method side by side (edges, counts, GVF, edge stability); check the shuffle
// (consecutive images within a shard against random pairs: hierarchical, unshuffled data has
// consecutive images far more alike); and pick random samples of each class for a montage. The
// reading (pass 1) can run in parts, one process each (`audit --shard I/N`): the parts' passes,
// appended in shard order, finish into exactly the audit of the whole.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/core/shard.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/metric_values.hpp"
#include "graspscope/sessions/quality_bins.hpp"
#include "graspscope/sessions/tensor_dataset_reader.hpp"

namespace graspscope::sessions {

struct AuditOptions {
  std::string metric = "robust_ferrari_canny";
  std::string collision_field = "collision_free";  // used when the dataset has it
  std::string image_field = "depth_ims_tf_table";  // for the shuffle check and the montage
  BinOptions bins;  // bins.method: the method of the labels and the montage
  int bootstraps = 10;
  std::size_t bootstrap_sample = 200000;
  int samples_per_class = 8;
  std::size_t shuffle_pairs_per_shard = 256;
  std::uint64_t seed = 0;
  bool strict = false;  // damage is an Error instead of a skipped, counted shard
  // The fields to read and check; empty: every field. The metric and the collision field (when
  // the dataset has it) are always read; without the image field there is no shuffle check
  // and no class samples. Every field's files must still be there.
  std::vector<std::string> fields;
  bool progress = false;  // shards read so far, with the time left, on a terminal
};

struct FieldReport {
  NpyType type = NpyType::kFloat32;
  std::vector<std::size_t> datapoint_shape;
  std::size_t shards = 0;
  std::size_t count = 0;
};

struct DamagedShard {
  int shard = 0;
  std::filesystem::path file;
  std::string reason;
};

struct MethodReport {
  Binning binning;
  EdgeStability stability;
};

struct ShuffleCheck {
  bool measured = false;     // the dataset has the image field with at least two rows a shard
  double consecutive = 0.0;  // mean absolute difference of consecutive images, metres
  double random = 0.0;       // the same for random pairs within a shard
  double ratio = 0.0;        // consecutive / random: about 1 when shuffled
  bool flagged = false;      // ratio < kUnshuffledRatio
};
inline constexpr double kUnshuffledRatio = 0.8;

struct ClassSamples {
  int label = 0;
  std::vector<cv::Mat> images;    // float32 H x W
  std::vector<std::size_t> rows;  // datapoint index in the audited order
};

struct GRASPSCOPE_SESSIONS_API AuditResult {
  std::size_t count = 0;                            // datapoints in good shards
  std::vector<std::pair<int, std::size_t>> shards;  // good shards: number, rows
  std::size_t collisions = 0, positives = 0, nonfinite = 0;
  bool collision_flags = false;               // from collision_field, not metric == 0
  std::map<std::string, FieldReport> fields;  // the fields read
  std::vector<DamagedShard> damaged;
  std::vector<MethodReport> methods;  // every method, in all_bin_methods() order
  MetricValues metric;                // the metric of every good datapoint
  std::vector<std::uint8_t> collided;
  ShuffleCheck shuffle;
  std::vector<ClassSamples> samples;  // of options.bins.method
  const MethodReport& method(BinMethod m) const;
};

// Error naming the dataset when the metric field or a field asked for is missing (listing the
// fields), no shard is left, or (strict) at the first damaged shard.
GRASPSCOPE_SESSIONS_API AuditResult audit_dataset(TensorDatasetReader& reader,
                                                  const AuditOptions& options);

// A field's format in a shard: its dtype and the shape of one datapoint.
using FieldFormat = std::pair<NpyType, std::vector<std::size_t>>;

// Sums of mean absolute differences between images, and how many pairs they hold.
struct ShuffleSums {
  double consecutive = 0.0, random = 0.0;
  std::size_t consecutive_pairs = 0, random_pairs = 0;
  void add(const ShuffleSums& other) {
    consecutive += other.consecutive;
    random += other.random;
    consecutive_pairs += other.consecutive_pairs;
    random_pairs += other.random_pairs;
  }
};

// A shard that pass 1 read whole; its formats are still to be compared with the other shards'.
struct PassShard {
  int number = 0;
  std::size_t rows = 0;
  ShuffleSums shuffle;
  // Its files (field index, path) whose names are not <field>_%05d.npz (e.g. _000001.npz): the
  // file a format damage names.
  std::vector<std::pair<std::uint32_t, std::filesystem::path>> unusual_files;
};

// Pass 1 over some of a dataset's shards (all of them, or the part of a Shard): everything the
// rest of the audit needs, the shards in order.
struct GRASPSCOPE_SESSIONS_API AuditPass {
  std::filesystem::path dataset;                   // as given
  std::vector<std::string> fields;                 // the fields read, sorted
  bool collision_flags = false;                    // the dataset has options.collision_field
  std::vector<std::vector<FieldFormat>> distinct;  // per field: the formats its shards have
  std::vector<std::uint32_t> formats;              // shard x field: an index into distinct
  std::vector<PassShard> shards;                   // read whole
  std::vector<DamagedShard> damaged;               // at reading
  MetricValues metric;                             // of shards, one after another
  std::vector<std::uint8_t> collided;
  // Appends the pass over the shards that follow this one's, of the same dataset and fields.
  void append(AuditPass&& later);
};

// Pass 1 over the dataset shards that part holds (the shards in number order, split as
// Shard::first/last say). Errors as audit_dataset's, but an empty part is no error.
GRASPSCOPE_SESSIONS_API AuditPass read_audit_pass(const TensorDatasetReader& reader,
                                                  const AuditOptions& options,
                                                  const Shard& part = {});

// The rest of the audit from the pass over every shard: the formats compared (a shard whose
// format is not its field's majority is damaged), the counts, every binning method with its
// stability, the shuffle check, and the class samples, whose images are read from images (the
// dataset; none: no samples). Errors as audit_dataset's.
GRASPSCOPE_SESSIONS_API AuditResult finish_audit(AuditPass pass, const AuditOptions& options,
                                                 TensorDatasetReader* images);

}  // namespace graspscope::sessions
