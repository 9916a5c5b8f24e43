#include "graspscope/sessions/dataset_audit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <span>

#include "graspscope/core/error.hpp"
#include "graspscope/core/heap_policy.hpp"
#include "graspscope/core/parallel.hpp"
#include "graspscope/core/progress.hpp"
#include "graspscope/core/random_stream.hpp"

namespace graspscope::sessions {
namespace {

std::string format_text(const FieldFormat& f) {
  std::string text = std::string(npy_descr(f.first)) + " rows of (";
  for (std::size_t i = 0; i < f.second.size(); ++i)
    text += (i ? ", " : "") + std::to_string(f.second[i]);
  return text + ")";
}

// What one shard gives, read on any thread: its damage, or its formats (one per field read, in
// the order of the fields read), metric values, collisions and shuffle sums.
struct ShardPass {
  std::optional<DamagedShard> damage;
  std::size_t rows = 0;
  std::vector<FieldFormat> formats;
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

void require_field(const TensorDatasetReader& reader, const std::string& field) {
  if (reader.has_field(field)) return;
  std::string list;
  for (const auto& f : reader.fields()) list += (list.empty() ? "" : ", ") + f;
  throw_file_error(reader.dir(), "has no field '" + field + "' (fields: " + list + ")");
}

// The fields to read, sorted: those asked for (all when none) with the metric and the collision
// flags.
std::vector<std::string> fields_to_read(const TensorDatasetReader& reader, const AuditOptions& o,
                                        bool collision_flags) {
  require_field(reader, o.metric);
  if (o.fields.empty()) return reader.fields();
  std::vector<std::string> fields = o.fields;
  for (const std::string& f : fields) require_field(reader, f);
  fields.push_back(o.metric);
  if (collision_flags) fields.push_back(o.collision_field);
  std::sort(fields.begin(), fields.end());
  fields.erase(std::unique(fields.begin(), fields.end()), fields.end());
  return fields;
}

// A damaged shard is skipped and counted, or with strict an error.
void record_damage(bool strict, const DamagedShard& damage, std::vector<DamagedShard>& damaged) {
  if (strict) throw_file_error(damage.file, damage.reason);
  damaged.push_back(damage);
}

// Pass 1 over one shard, the fields read all in memory at once.
ShardPass read_shard(const TensorDatasetReader& reader, const DatasetShard& shard,
                     const std::vector<std::string>& fields, const AuditOptions& o,
                     bool collision_flags, bool images, const RandomStream& random) {
  ShardPass pass;
  TensorDatasetReader::Loaded loaded = reader.load(shard, fields);
  if (loaded.damaged_file) {
    pass.damage = DamagedShard{shard.number, *loaded.damaged_file, loaded.damage};
    return pass;
  }
  pass.rows = loaded.rows;
  for (const std::string& field : fields) {
    const NpyArray& a = loaded.arrays.at(field);
    pass.formats.emplace_back(a.type, std::vector<std::size_t>(a.shape.begin() + 1, a.shape.end()));
  }
  const NpyArray& metric = loaded.arrays.at(o.metric);
  if (metric.element_count() != loaded.rows) {
    pass.damage = DamagedShard{shard.number, reader.file(shard, o.metric),
                               "the metric must hold one value per datapoint"};
    return pass;
  }
  pass.metric = npy_as_doubles(metric);
  if (collision_flags) {
    const NpyArray& flags = loaded.arrays.at(o.collision_field);
    if (flags.element_count() != loaded.rows) {
      pass.damage = DamagedShard{shard.number, reader.file(shard, o.collision_field),
                                 "collision flags must be one value per datapoint"};
      return pass;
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

// The files of a shard whose names are not the usual ones.
std::vector<std::pair<std::uint32_t, std::filesystem::path>> unusual_files(
    const TensorDatasetReader& reader, const DatasetShard& shard,
    const std::vector<std::string>& fields) {
  std::vector<std::pair<std::uint32_t, std::filesystem::path>> files;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    std::filesystem::path file = reader.file(shard, fields[f]);
    if (file != TensorDatasetReader::usual_file(reader.dir(), fields[f], shard.number))
      files.emplace_back(static_cast<std::uint32_t>(f), std::move(file));
  }
  return files;
}

// The file of a shard's field, as the reader named it.
std::filesystem::path file_of(const AuditPass& pass, const PassShard& shard, std::size_t field) {
  for (const auto& [f, file] : shard.unusual_files)
    if (f == field) return file;
  return TensorDatasetReader::usual_file(pass.dataset, pass.fields[field], shard.number);
}

// A field's format is what most of its shards have (among equals, the least in FieldFormat
// order); a shard with another is damaged, named by its first such field. The good shards'
// values stay in result's metric column, in shard order.
void keep_majority_formats(const AuditPass& pass, bool strict, ShuffleSums& shuffle,
                           AuditResult& result) {
  const std::size_t nf = pass.fields.size();
  std::vector<std::uint32_t> majority(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::vector<FieldFormat>& formats = pass.distinct[f];
    std::vector<std::size_t> votes(formats.size(), 0);
    for (std::size_t s = 0; s < pass.shards.size(); ++s) ++votes[pass.formats[s * nf + f]];
    for (std::uint32_t k = 1; k < formats.size(); ++k)
      if (votes[k] > votes[majority[f]] ||
          (votes[k] == votes[majority[f]] && formats[k] < formats[majority[f]]))
        majority[f] = k;
  }
  std::size_t first_row = 0;  // of the shard in the pass's metric column
  std::size_t kept = 0;       // values moved down over the rejected shards'
  for (std::size_t s = 0; s < pass.shards.size(); ++s) {
    const PassShard& shard = pass.shards[s];
    const std::size_t row = first_row;
    first_row += shard.rows;
    const std::uint32_t* formats = &pass.formats[s * nf];
    const auto odd = std::mismatch(formats, formats + nf, majority.begin()).first;
    if (odd != formats + nf) {
      const std::size_t f = static_cast<std::size_t>(odd - formats);
      record_damage(strict,
                    {shard.number, file_of(pass, shard, f),
                     format_text(pass.distinct[f][*odd]) + ", the field's other shards have " +
                         format_text(pass.distinct[f][majority[f]])},
                    result.damaged);
      continue;
    }
    result.metric.move_down(row, shard.rows, kept);
    std::copy_n(result.collided.begin() + row, shard.rows, result.collided.begin() + kept);
    kept += shard.rows;
    result.shards.emplace_back(shard.number, shard.rows);
    result.count += shard.rows;
    shuffle.add(shard.shuffle);
    for (std::size_t f = 0; f < nf; ++f) {
      FieldReport& report = result.fields[pass.fields[f]];
      const FieldFormat& format = pass.distinct[f][majority[f]];
      report.type = format.first;
      report.datapoint_shape = format.second;
      ++report.shards;
      report.count += shard.rows;
    }
  }
  result.metric.truncate(kept);
  result.collided.resize(kept);
  result.collided.shrink_to_fit();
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
  for (std::size_t i = 0; i < column.size(); ++i) {
    if (!std::isfinite(column.value(i))) {
      ++result.nonfinite;
      continue;
    }
    result.collisions += column.is_collision(i);
    result.positives += !column.is_collision(i) && column.value(i) > threshold;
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
  const std::size_t n = column.size();
  GS_CHECK(n < std::numeric_limits<std::uint32_t>::max(), "fewer than 2^32 datapoints");
  std::vector<std::int8_t> labels(n);  // at most 64 classes
  for (std::size_t i = 0; i < n; ++i)
    labels[i] = static_cast<std::int8_t>(binning.label_of(column.value(i), column.is_collision(i)));
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), random.engine());
  std::vector<ClassSamples> samples(static_cast<std::size_t>(binning.classes));
  for (int c = 0; c < binning.classes; ++c) samples[c].label = c;
  for (const std::uint32_t row : order) {
    const int label = labels[row];
    if (label < 0) continue;
    auto& s = samples[label];
    if (static_cast<int>(s.rows.size()) < per_class) s.rows.push_back(row);
  }
  return samples;
}

// Whether a sample's row is among rows first_row .. first_row + rows - 1, the rows of one shard.
bool holds_sample(const std::vector<ClassSamples>& samples, std::size_t first_row,
                  std::size_t rows) {
  return std::any_of(samples.begin(), samples.end(), [&](const ClassSamples& s) {
    return std::any_of(s.rows.begin(), s.rows.end(),
                       [&](std::size_t r) { return r >= first_row && r < first_row + rows; });
  });
}

// The images (the first channel) of the samples in one shard's rows; each sample's slot is
// written by the one shard that holds its row.
void read_shard_samples(const TensorDatasetReader& reader, const DatasetShard& shard,
                        const std::string& image_field, std::size_t first_row, std::size_t rows,
                        std::vector<ClassSamples>& samples) {
  const auto loaded = reader.load(shard, {image_field});
  const NpyArray& array = loaded.arrays.at(image_field);
  const int h = array.shape.size() > 1 ? static_cast<int>(array.shape[1]) : 1;
  const int w = array.shape.size() > 2 ? static_cast<int>(array.shape[2]) : 1;
  const std::size_t size = array.element_count() / rows;
  // Depth images are float32 in Dex-Net datasets: read in place; other types are converted.
  const auto copy = [&](const auto* values) {
    for (auto& s : samples)
      for (std::size_t k = 0; k < s.rows.size(); ++k) {
        if (s.rows[k] < first_row || s.rows[k] >= first_row + rows) continue;
        cv::Mat image(h, w, CV_32FC1);
        const auto* src = &values[(s.rows[k] - first_row) * size];
        for (int p = 0; p < h * w; ++p)
          image.at<float>(p / w, p % w) = static_cast<float>(src[p * (size / (h * w))]);
        s.images[k] = image;
      }
  };
  if (array.type == NpyType::kFloat32) {
    copy(array.values<float>().data());
  } else {
    const std::vector<double> v = npy_as_doubles(array);
    copy(v.data());
  }
}

// The second pass, over just the good shards that hold samples, on all cores.
void read_sample_images(const TensorDatasetReader& reader, const std::string& image_field,
                        const std::vector<std::pair<int, std::size_t>>& shards,
                        std::vector<ClassSamples>& samples) {
  struct Holder {
    const DatasetShard* shard;
    std::size_t first_row, rows;
  };
  std::vector<Holder> holders;
  std::size_t first_row = 0;
  for (const auto& [number, rows] : shards) {
    if (holds_sample(samples, first_row, rows)) {
      const auto shard =
          std::find_if(reader.shards().begin(), reader.shards().end(),
                       [number = number](const DatasetShard& d) { return d.number == number; });
      if (shard == reader.shards().end())
        throw_file_error(reader.dir(), "has no shard " + std::to_string(number) +
                                           " any more, which the audit read");
      holders.push_back({&*shard, first_row, rows});
    }
    first_row += rows;
  }
  for (auto& s : samples) s.images.resize(s.rows.size());
  parallel_for(holders.size(), [&](std::size_t i) {
    read_shard_samples(reader, *holders[i].shard, image_field, holders[i].first_row,
                       holders[i].rows, samples);
  });
}

}  // namespace

const MethodReport& AuditResult::method(BinMethod m) const {
  for (const MethodReport& r : methods)
    if (r.binning.method == m) return r;
  GS_CHECK(false, "every method is audited");
}

void AuditPass::append(AuditPass&& later) {
  GS_CHECK(later.dataset == dataset && later.fields == fields, "passes over one dataset");
  const std::size_t nf = fields.size();
  std::vector<std::vector<std::uint32_t>> index(nf);  // later's formats in this pass's table
  for (std::size_t f = 0; f < nf; ++f)
    for (FieldFormat& format : later.distinct[f]) {
      std::vector<FieldFormat>& known = distinct[f];
      const auto it = std::find(known.begin(), known.end(), format);
      index[f].push_back(static_cast<std::uint32_t>(it - known.begin()));
      if (it == known.end()) known.push_back(std::move(format));
    }
  for (std::size_t s = 0; s < later.shards.size(); ++s)
    for (std::size_t f = 0; f < nf; ++f) formats.push_back(index[f][later.formats[s * nf + f]]);
  std::move(later.shards.begin(), later.shards.end(), std::back_inserter(shards));
  std::move(later.damaged.begin(), later.damaged.end(), std::back_inserter(damaged));
  metric.append(later.metric);
  collided.insert(collided.end(), later.collided.begin(), later.collided.end());
}

AuditPass read_audit_pass(const TensorDatasetReader& reader, const AuditOptions& o,
                          const Shard& part) {
  o.bins.validate("audit");
  keep_large_buffers_in_heap();  // one shard's arrays after another
  AuditPass pass;
  pass.dataset = reader.dir();
  pass.collision_flags = reader.has_field(o.collision_field);
  pass.fields = fields_to_read(reader, o, pass.collision_flags);
  const std::size_t nf = pass.fields.size();
  pass.distinct.resize(nf);
  const bool images = std::binary_search(pass.fields.begin(), pass.fields.end(), o.image_field);
  const RandomStream random(o.seed);
  const std::vector<DatasetShard>& all = reader.shards();
  const std::span<const DatasetShard> shards(all.data() + part.first(all.size()),
                                             all.data() + part.last(all.size()));
  const std::size_t in_flight = 2 * static_cast<std::size_t>(thread_count());
  std::vector<ShardPass> slots(in_flight);
  Progress progress("audit shards", shards.size(), o.progress);
  ordered_pipeline(
      shards.size(), in_flight,
      [&](std::size_t i) {
        slots[i % in_flight] =
            read_shard(reader, shards[i], pass.fields, o, pass.collision_flags, images, random);
      },
      [&](std::size_t i) {
        ShardPass read = std::move(slots[i % in_flight]);
        progress.advance();
        if (read.damage) return record_damage(o.strict, *read.damage, pass.damaged);
        pass.shards.push_back({shards[i].number, read.rows, read.shuffle,
                               unusual_files(reader, shards[i], pass.fields)});
        if (pass.metric.empty()) {
          // Room for every shard the size of the first (a dataset's shards are, but its last):
          // the column grown by doubling would take up to twice its size, and the heap keeps
          // the buffers it outgrew.
          const std::size_t rows = read.rows * (shards.size() - i);
          pass.metric.reserve(rows);
          pass.collided.reserve(rows);  // a flag a row, from collision_free or metric == 0
        }
        pass.metric.append(read.metric);
        pass.collided.insert(pass.collided.end(), read.collided.begin(), read.collided.end());
        for (std::size_t f = 0; f < nf; ++f) {
          std::vector<FieldFormat>& known = pass.distinct[f];
          const auto it = std::find(known.begin(), known.end(), read.formats[f]);
          pass.formats.push_back(static_cast<std::uint32_t>(it - known.begin()));
          if (it == known.end()) known.push_back(std::move(read.formats[f]));
        }
      });
  return pass;
}

AuditResult finish_audit(AuditPass pass, const AuditOptions& o, TensorDatasetReader* images) {
  o.bins.validate("audit");
  AuditResult result;
  result.collision_flags = pass.collision_flags;
  result.damaged = std::move(pass.damaged);
  result.metric = std::move(pass.metric);
  result.collided = std::move(pass.collided);
  ShuffleSums shuffle;
  keep_majority_formats(pass, o.strict, shuffle, result);
  if (result.count == 0)
    throw_file_error(pass.dataset, "no readable shard left (" +
                                       std::to_string(result.damaged.size()) + " damaged)");
  result.shuffle = shuffle_check(shuffle);

  const MetricColumn column{result.metric, result.collided};
  count_metric_values(column, o.bins.threshold, result);
  RandomStream random(o.seed);
  result.methods =
      bin_with_every_method(column, o, pass.dataset.string() + ": " + o.metric, random);

  // Random samples of each class of the chosen method, read in a second pass over just the
  // shards that hold them.
  const bool read_images =
      std::binary_search(pass.fields.begin(), pass.fields.end(), o.image_field);
  if (images && read_images && o.samples_per_class > 0) {
    result.samples = pick_class_samples(result.method(o.bins.method).binning, column,
                                        o.samples_per_class, random);
    read_sample_images(*images, o.image_field, result.shards, result.samples);
  }
  return result;
}

AuditResult audit_dataset(TensorDatasetReader& reader, const AuditOptions& o) {
  return finish_audit(read_audit_pass(reader, o), o, &reader);
}

}  // namespace graspscope::sessions
