#include "graspscope/sessions/dataset_audit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <span>

#include "graspscope/core/error.hpp"
#include "graspscope/core/heap_policy.hpp"
#include "graspscope/core/random_stream.hpp"

namespace graspscope::sessions {
namespace {

using Format = std::pair<NpyType, std::vector<std::size_t>>;

Format format_of(const NpyArray& a) { return {a.type, {a.shape.begin() + 1, a.shape.end()}}; }

std::string format_text(const Format& f) {
  std::string text = std::string(npy_descr(f.first)) + " rows of (";
  for (std::size_t i = 0; i < f.second.size(); ++i)
    text += (i ? ", " : "") + std::to_string(f.second[i]);
  return text + ")";
}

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

// What one good shard contributes before the formats are compared.
struct ShardPass {
  int number = 0;
  std::size_t rows = 0;
  std::map<std::string, Format> formats;
  std::map<std::string, std::filesystem::path> files;
  std::vector<double> metric;
  std::vector<std::uint8_t> collided;
  ShuffleSums shuffle;
};

template <typename T>
double mean_abs_difference(const T* a, const T* b, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += std::abs(static_cast<double>(a[i]) - b[i]);
  return s / static_cast<double>(n);
}

template <typename T>
void measure_shuffle(std::span<const T> v, std::size_t rows, std::size_t pairs,
                     RandomStream& random, ShuffleSums& sums) {
  const std::size_t size = v.size() / rows;
  if (size == 0) return;
  for (std::size_t i = 0; i + 1 < rows; ++i) {
    sums.consecutive += mean_abs_difference(&v[i * size], &v[(i + 1) * size], size);
    ++sums.consecutive_pairs;
  }
  std::uniform_int_distribution<std::size_t> pick(0, rows - 1);
  for (std::size_t p = 0; p < pairs; ++p) {
    const std::size_t i = pick(random.engine()), j = pick(random.engine());
    if (i == j) continue;
    sums.random += mean_abs_difference(&v[i * size], &v[j * size], size);
    ++sums.random_pairs;
  }
}

// Depth images are float32 in Dex-Net datasets: read in place; other types are converted.
void measure_shuffle(const NpyArray& images, std::size_t pairs, RandomStream& random,
                     ShuffleSums& sums) {
  const std::size_t rows = images.shape[0];
  if (rows < 2) return;
  if (images.type == NpyType::kFloat32) {
    measure_shuffle(images.values<float>(), rows, pairs, random, sums);
  } else {
    const std::vector<double> v = npy_as_doubles(images);
    measure_shuffle(std::span<const double>(v), rows, pairs, random, sums);
  }
}

void require_metric_field(const TensorDatasetReader& reader, const std::string& metric) {
  if (reader.has_field(metric)) return;
  std::string list;
  for (const auto& f : reader.fields()) list += (list.empty() ? "" : ", ") + f;
  throw_file_error(reader.dir(), "has no field '" + metric + "' (fields: " + list + ")");
}

// A damaged shard is skipped and counted, or with strict an error.
void record_damage(bool strict, int shard, const std::filesystem::path& file,
                   const std::string& reason, AuditResult& result) {
  if (strict) throw_file_error(file, reason);
  result.damaged.push_back({shard, file, reason});
}

// Pass 1 over one shard, every field in memory at once; nothing (the damage recorded) when a file
// is damaged or the metric or the collision flags are not one value per datapoint.
std::optional<ShardPass> read_shard(TensorDatasetReader& reader, const DatasetShard& shard,
                                    const AuditOptions& o, bool images, const RandomStream& random,
                                    AuditResult& result) {
  TensorDatasetReader::Loaded loaded = reader.load(shard);
  if (loaded.damaged_file) {
    record_damage(o.strict, shard.number, *loaded.damaged_file, loaded.damage, result);
    return std::nullopt;
  }
  ShardPass pass;
  pass.number = shard.number;
  pass.rows = loaded.rows;
  pass.files = shard.files;
  for (const auto& [field, array] : loaded.arrays) pass.formats[field] = format_of(array);
  const NpyArray& metric = loaded.arrays.at(o.metric);
  if (metric.element_count() != loaded.rows) {
    record_damage(o.strict, shard.number, shard.files.at(o.metric),
                  "the metric must hold one value per datapoint", result);
    return std::nullopt;
  }
  pass.metric = npy_as_doubles(metric);
  if (result.collision_flags) {
    const NpyArray& flags = loaded.arrays.at(o.collision_field);
    if (flags.element_count() != loaded.rows) {
      record_damage(o.strict, shard.number, shard.files.at(o.collision_field),
                    "collision flags must be one value per datapoint", result);
      return std::nullopt;
    }
    for (double f : npy_as_doubles(flags)) pass.collided.push_back(f == 0.0);
  } else {
    for (double v : pass.metric) pass.collided.push_back(v == 0.0);
  }
  RandomStream shard_random = random.substream(static_cast<std::uint64_t>(shard.number));
  if (images)
    measure_shuffle(loaded.arrays.at(o.image_field), o.shuffle_pairs_per_shard, shard_random,
                    pass.shuffle);
  return pass;
}

// A field's format is what most of its shards have; the others are damaged.
std::map<std::string, Format> majority_formats(const std::vector<ShardPass>& passes) {
  std::map<std::string, std::map<Format, std::size_t>> votes;
  for (const ShardPass& p : passes)
    for (const auto& [field, format] : p.formats) ++votes[field][format];
  std::map<std::string, Format> majority;
  for (const auto& [field, counts] : votes)
    majority[field] = std::max_element(counts.begin(), counts.end(), [](auto& a, auto& b) {
                        return a.second < b.second;
                      })->first;
  return majority;
}

// Records the first field of the shard whose format is not the majority's.
bool has_majority_formats(const ShardPass& p, const std::map<std::string, Format>& majority,
                          bool strict, AuditResult& result) {
  for (const auto& [field, format] : p.formats) {
    if (format != majority.at(field)) {
      record_damage(strict, p.number, p.files.at(field),
                    format_text(format) + ", the field's other shards have " +
                        format_text(majority.at(field)),
                    result);
      return false;
    }
  }
  return true;
}

void add_good_shard(const ShardPass& p, AuditResult& result) {
  result.shards.emplace_back(p.number, p.rows);
  result.count += p.rows;
  result.metric.insert(result.metric.end(), p.metric.begin(), p.metric.end());
  result.collided.insert(result.collided.end(), p.collided.begin(), p.collided.end());
  for (const auto& [field, format] : p.formats) {
    FieldReport& f = result.fields[field];
    f.type = format.first;
    f.datapoint_shape = format.second;
    ++f.shards;
    f.count += p.rows;
  }
}

ShuffleCheck shuffle_check(const ShuffleSums& sums) {
  ShuffleCheck check;
  if (sums.consecutive_pairs > 0 && sums.random_pairs > 0 && sums.random > 0) {
    check.measured = true;
    check.consecutive = sums.consecutive / static_cast<double>(sums.consecutive_pairs);
    check.random = sums.random / static_cast<double>(sums.random_pairs);
    check.ratio = check.consecutive / check.random;
    check.flagged = check.ratio < kUnshuffledRatio;
  }
  return check;
}

void count_metric_values(const MetricColumn& column, double threshold, AuditResult& result) {
  for (std::size_t i = 0; i < column.values.size(); ++i) {
    if (!std::isfinite(column.values[i])) {
      ++result.nonfinite;
      continue;
    }
    result.collisions += column.is_collision(i);
    result.positives += !column.is_collision(i) && column.values[i] > threshold;
  }
}

std::vector<MethodReport> bin_with_every_method(const MetricColumn& column, const AuditOptions& o,
                                                const std::string& source,
                                                const RandomStream& random) {
  std::vector<MethodReport> methods;
  for (BinMethod m : all_bin_methods()) {
    BinOptions options = o.bins;
    options.method = m;
    MethodReport report;
    report.binning = bin_metric(column, options, source);
    RandomStream stability_random = random.substream(1000 + static_cast<int>(m));
    report.stability = edge_stability(column, options, report.binning, stability_random,
                                      o.bootstraps, o.bootstrap_sample);
    methods.push_back(std::move(report));
  }
  return methods;
}

// Up to per_class random rows of each class (their images still to read).
std::vector<ClassSamples> pick_class_samples(const Binning& binning, const MetricColumn& column,
                                             int per_class, RandomStream& random) {
  const std::vector<std::int32_t> labels = label_values(binning, column);
  std::vector<std::size_t> order(labels.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), random.engine());
  std::vector<ClassSamples> samples(static_cast<std::size_t>(binning.classes));
  for (int c = 0; c < binning.classes; ++c) samples[c].label = c;
  for (std::size_t row : order) {
    const int label = labels[row];
    if (label < 0) continue;
    auto& s = samples[label];
    if (static_cast<int>(s.rows.size()) < per_class) s.rows.push_back(row);
  }
  return samples;
}

// The images (the first channel) of the samples among rows first_row .. first_row + rows - 1,
// the rows of one shard; the shard is read only when it holds any.
void read_shard_samples(TensorDatasetReader& reader, const DatasetShard& shard,
                        const std::string& image_field, std::size_t first_row, std::size_t rows,
                        std::vector<ClassSamples>& samples) {
  const auto in_shard = [&](std::size_t r) { return r >= first_row && r < first_row + rows; };
  if (std::none_of(samples.begin(), samples.end(), [&](const ClassSamples& s) {
        return std::any_of(s.rows.begin(), s.rows.end(), in_shard);
      }))
    return;
  const auto loaded = reader.load(shard, {image_field});
  const NpyArray& array = loaded.arrays.at(image_field);
  const std::vector<double> v = npy_as_doubles(array);
  const int h = array.shape.size() > 1 ? static_cast<int>(array.shape[1]) : 1;
  const int w = array.shape.size() > 2 ? static_cast<int>(array.shape[2]) : 1;
  const std::size_t size = v.size() / rows;
  for (auto& s : samples) {
    if (s.images.size() < s.rows.size()) s.images.resize(s.rows.size());
    for (std::size_t k = 0; k < s.rows.size(); ++k) {
      if (!in_shard(s.rows[k])) continue;
      cv::Mat image(h, w, CV_32FC1);
      const double* src = &v[(s.rows[k] - first_row) * size];
      for (int p = 0; p < h * w; ++p)
        image.at<float>(p / w, p % w) = static_cast<float>(src[p * (size / (h * w))]);
      s.images[k] = image;
    }
  }
}

// The second pass, over the good shards in the audited order.
void read_sample_images(TensorDatasetReader& reader, const std::string& image_field,
                        const std::vector<std::pair<int, std::size_t>>& shards,
                        std::vector<ClassSamples>& samples) {
  std::size_t first_row = 0;
  for (const auto& [number, rows] : shards) {
    const auto shard =
        std::find_if(reader.shards().begin(), reader.shards().end(),
                     [number = number](const DatasetShard& d) { return d.number == number; });
    read_shard_samples(reader, *shard, image_field, first_row, rows, samples);
    first_row += rows;
  }
}

}  // namespace

const MethodReport& AuditResult::method(BinMethod m) const {
  for (const MethodReport& r : methods)
    if (r.binning.method == m) return r;
  GS_CHECK(false, "every method is audited");
}

AuditResult audit_dataset(TensorDatasetReader& reader, const AuditOptions& o) {
  o.bins.validate("audit");
  keep_large_buffers_in_heap();  // one shard's arrays after another
  require_metric_field(reader, o.metric);
  AuditResult result;
  result.collision_flags = reader.has_field(o.collision_field);
  const bool images = reader.has_field(o.image_field);
  RandomStream random(o.seed);

  // Pass 1: every field of every shard, one shard in memory at a time.
  std::vector<ShardPass> passes;
  for (const DatasetShard& shard : reader.shards())
    if (auto pass = read_shard(reader, shard, o, images, random, result))
      passes.push_back(std::move(*pass));

  const std::map<std::string, Format> majority = majority_formats(passes);
  ShuffleSums shuffle;
  for (const ShardPass& p : passes) {
    if (!has_majority_formats(p, majority, o.strict, result)) continue;
    add_good_shard(p, result);
    shuffle.add(p.shuffle);
  }
  if (result.count == 0)
    throw_file_error(reader.dir(), "no readable shard left (" +
                                       std::to_string(result.damaged.size()) + " damaged)");
  result.shuffle = shuffle_check(shuffle);

  const MetricColumn column{result.metric, result.collided};
  count_metric_values(column, o.bins.threshold, result);
  result.methods =
      bin_with_every_method(column, o, reader.dir().string() + ": " + o.metric, random);

  // Random samples of each class of the chosen method, read in a second pass over just the
  // shards that hold them.
  if (images && o.samples_per_class > 0) {
    result.samples = pick_class_samples(result.method(o.bins.method).binning, column,
                                        o.samples_per_class, random);
    read_sample_images(reader, o.image_field, result.shards, result.samples);
  }
  return result;
}

}  // namespace graspscope::sessions
