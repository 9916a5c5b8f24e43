#include "graspscope/sessions/dataset_audit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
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

// What one good shard contributes before the formats are compared.
struct ShardPass {
  int number = 0;
  std::size_t rows = 0;
  std::map<std::string, Format> formats;
  std::map<std::string, std::filesystem::path> files;
  std::vector<double> metric;
  std::vector<std::uint8_t> collided;
  double consecutive = 0.0, random = 0.0;  // sums of mean absolute differences
  std::size_t consecutive_pairs = 0, random_pairs = 0;
};

template <typename T>
double mean_abs_difference(const T* a, const T* b, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += std::abs(static_cast<double>(a[i]) - b[i]);
  return s / static_cast<double>(n);
}

template <typename T>
void measure_shuffle(std::span<const T> v, std::size_t rows, std::size_t pairs,
                     RandomStream& random, ShardPass& pass) {
  const std::size_t size = v.size() / rows;
  if (size == 0) return;
  for (std::size_t i = 0; i + 1 < rows; ++i) {
    pass.consecutive += mean_abs_difference(&v[i * size], &v[(i + 1) * size], size);
    ++pass.consecutive_pairs;
  }
  std::uniform_int_distribution<std::size_t> pick(0, rows - 1);
  for (std::size_t p = 0; p < pairs; ++p) {
    const std::size_t i = pick(random.engine()), j = pick(random.engine());
    if (i == j) continue;
    pass.random += mean_abs_difference(&v[i * size], &v[j * size], size);
    ++pass.random_pairs;
  }
}

// Depth images are float32 in Dex-Net datasets: read in place; other types are converted.
void measure_shuffle(const NpyArray& images, std::size_t pairs, RandomStream& random,
                     ShardPass& pass) {
  const std::size_t rows = images.shape[0];
  if (rows < 2) return;
  if (images.type == NpyType::kFloat32) {
    measure_shuffle(images.values<float>(), rows, pairs, random, pass);
  } else {
    const std::vector<double> v = npy_as_doubles(images);
    measure_shuffle(std::span<const double>(v), rows, pairs, random, pass);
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
  const std::string where = reader.dir().string();
  if (!reader.has_field(o.metric)) {
    std::string list;
    for (const auto& f : reader.fields()) list += (list.empty() ? "" : ", ") + f;
    throw_file_error(reader.dir(), "has no field '" + o.metric + "' (fields: " + list + ")");
  }
  AuditResult result;
  result.collision_flags = reader.has_field(o.collision_field);
  const bool images = reader.has_field(o.image_field);
  RandomStream random(o.seed);
  auto record_damage = [&](int shard, const std::filesystem::path& file,
                           const std::string& reason) {
    if (o.strict) throw_file_error(file, reason);
    result.damaged.push_back({shard, file, reason});
  };

  // Pass 1: every field of every shard, one shard in memory at a time.
  std::vector<ShardPass> passes;
  for (const DatasetShard& shard : reader.shards()) {
    TensorDatasetReader::Loaded loaded = reader.load(shard);
    if (loaded.damaged_file) {
      record_damage(shard.number, *loaded.damaged_file, loaded.damage);
      continue;
    }
    ShardPass pass;
    pass.number = shard.number;
    pass.rows = loaded.rows;
    pass.files = shard.files;
    for (const auto& [field, array] : loaded.arrays) pass.formats[field] = format_of(array);
    const NpyArray& metric = loaded.arrays.at(o.metric);
    if (metric.element_count() != loaded.rows) {
      record_damage(shard.number, shard.files.at(o.metric),
                    "the metric must hold one value per datapoint");
      continue;
    }
    pass.metric = npy_as_doubles(metric);
    if (result.collision_flags) {
      const NpyArray& flags = loaded.arrays.at(o.collision_field);
      if (flags.element_count() != loaded.rows) {
        record_damage(shard.number, shard.files.at(o.collision_field),
                      "collision flags must be one value per datapoint");
        continue;
      }
      for (double f : npy_as_doubles(flags)) pass.collided.push_back(f == 0.0);
    } else {
      for (double v : pass.metric) pass.collided.push_back(v == 0.0);
    }
    RandomStream shard_random = random.substream(static_cast<std::uint64_t>(shard.number));
    if (images)
      measure_shuffle(loaded.arrays.at(o.image_field), o.shuffle_pairs_per_shard, shard_random,
                      pass);
    passes.push_back(std::move(pass));
  }

  // A field's format is what most of its shards have; the others are damaged.
  std::map<std::string, std::map<Format, std::size_t>> votes;
  for (const ShardPass& p : passes)
    for (const auto& [field, format] : p.formats) ++votes[field][format];
  std::map<std::string, Format> majority;
  for (const auto& [field, counts] : votes)
    majority[field] = std::max_element(counts.begin(), counts.end(), [](auto& a, auto& b) {
                        return a.second < b.second;
                      })->first;
  double consecutive = 0, random_sum = 0;
  std::size_t consecutive_n = 0, random_n = 0;
  for (ShardPass& p : passes) {
    bool good = true;
    for (const auto& [field, format] : p.formats) {
      if (format != majority[field]) {
        record_damage(p.number, p.files.at(field),
                      format_text(format) + ", the field's other shards have " +
                          format_text(majority[field]));
        good = false;
        break;
      }
    }
    if (!good) continue;
    result.shards.emplace_back(p.number, p.rows);
    result.count += p.rows;
    result.metric.insert(result.metric.end(), p.metric.begin(), p.metric.end());
    result.collided.insert(result.collided.end(), p.collided.begin(), p.collided.end());
    consecutive += p.consecutive;
    consecutive_n += p.consecutive_pairs;
    random_sum += p.random;
    random_n += p.random_pairs;
    for (const auto& [field, format] : p.formats) {
      FieldReport& f = result.fields[field];
      f.type = format.first;
      f.datapoint_shape = format.second;
      ++f.shards;
      f.count += p.rows;
    }
  }
  if (result.count == 0)
    throw_file_error(reader.dir(), "no readable shard left (" +
                                       std::to_string(result.damaged.size()) + " damaged)");
  if (consecutive_n > 0 && random_n > 0 && random_sum > 0) {
    result.shuffle.measured = true;
    result.shuffle.consecutive = consecutive / static_cast<double>(consecutive_n);
    result.shuffle.random = random_sum / static_cast<double>(random_n);
    result.shuffle.ratio = result.shuffle.consecutive / result.shuffle.random;
    result.shuffle.flagged = result.shuffle.ratio < kUnshuffledRatio;
  }

  const MetricColumn column{result.metric, result.collided};
  for (std::size_t i = 0; i < result.metric.size(); ++i) {
    if (!std::isfinite(result.metric[i])) {
      ++result.nonfinite;
      continue;
    }
    result.collisions += column.is_collision(i);
    result.positives += !column.is_collision(i) && result.metric[i] > o.bins.threshold;
  }
  for (BinMethod m : all_bin_methods()) {
    BinOptions options = o.bins;
    options.method = m;
    MethodReport report;
    report.binning = bin_metric(column, options, where + ": " + o.metric);
    RandomStream stability_random = random.substream(1000 + static_cast<int>(m));
    report.stability = edge_stability(column, options, report.binning, stability_random,
                                      o.bootstraps, o.bootstrap_sample);
    result.methods.push_back(std::move(report));
  }

  // Random samples of each class of the chosen method, read in a second pass over just the
  // shards that hold them.
  if (images && o.samples_per_class > 0) {
    const Binning& binning = result.method(o.bins.method).binning;
    const std::vector<std::int32_t> labels = label_values(binning, column);
    std::vector<std::size_t> order(labels.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), random.engine());
    result.samples.resize(static_cast<std::size_t>(binning.classes));
    for (int c = 0; c < binning.classes; ++c) result.samples[c].label = c;
    for (std::size_t row : order) {
      const int label = labels[row];
      if (label < 0) continue;
      auto& s = result.samples[label];
      if (static_cast<int>(s.rows.size()) < o.samples_per_class) s.rows.push_back(row);
    }
    std::size_t first_row = 0;
    for (const auto& [number, rows] : result.shards) {
      const std::size_t end_row = first_row + rows;
      const auto needed = [&](std::size_t r) { return r >= first_row && r < end_row; };
      bool wanted = false;
      for (const auto& s : result.samples)
        wanted = wanted || std::any_of(s.rows.begin(), s.rows.end(), needed);
      if (wanted) {
        const auto shard = std::find_if(reader.shards().begin(), reader.shards().end(),
                                        [&](const DatasetShard& d) { return d.number == number; });
        const auto loaded = reader.load(*shard, {o.image_field});
        const NpyArray& array = loaded.arrays.at(o.image_field);
        const std::vector<double> v = npy_as_doubles(array);
        const int h = array.shape.size() > 1 ? static_cast<int>(array.shape[1]) : 1;
        const int w = array.shape.size() > 2 ? static_cast<int>(array.shape[2]) : 1;
        const std::size_t size = v.size() / rows;
        for (auto& s : result.samples) {
          if (s.images.size() < s.rows.size()) s.images.resize(s.rows.size());
          for (std::size_t k = 0; k < s.rows.size(); ++k) {
            if (!needed(s.rows[k])) continue;
            cv::Mat image(h, w, CV_32FC1);
            const double* src = &v[(s.rows[k] - first_row) * size];
            for (int p = 0; p < h * w; ++p)  // the first channel
              image.at<float>(p / w, p % w) = static_cast<float>(src[p * (size / (h * w))]);
            s.images[k] = image;
          }
        }
      }
      first_row = end_row;
    }
  }
  return result;
}

}  // namespace graspscope::sessions
