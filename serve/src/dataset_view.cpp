#include "dataset_view.hpp"

#include <algorithm>

#include "api_error.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/random_stream.hpp"
#include "graspscope/sessions/datapoint_image.hpp"

namespace graspscope::serve {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kImageShardsKept = 4;
constexpr std::size_t kBinningsKept = 8;

bool is_scalar_per_datapoint(const NpyArray& a) {
  return a.shape.size() == 1 || (a.shape.size() == 2 && a.shape[1] == 1);
}

}  // namespace

DatasetView::DatasetView(fs::path folder) : reader_(std::move(folder)) {}

void DatasetView::read_offsets_locked() {
  if (have_offsets_) return;
  // The smallest field to learn each shard's rows: one value a datapoint when there is one.
  std::string field = reader_.fields().front();
  for (const char* f : {"collision_free", "robust_ferrari_canny", "ferrari_canny"})
    if (reader_.has_field(f)) {
      field = f;
      break;
    }
  offsets_.assign(1, 0);
  damaged_.clear();
  for (const sessions::DatasetShard& shard : reader_.shards()) {
    const auto loaded = reader_.load(shard, {field});
    damaged_.push_back(loaded.damaged_file.has_value());
    offsets_.push_back(offsets_.back() + (loaded.damaged_file ? 0 : loaded.rows));
  }
  have_offsets_ = true;
}

const std::vector<float>& DatasetView::column_locked(const std::string& field) {
  if (const auto found = columns_.find(field); found != columns_.end()) return found->second;
  if (!reader_.has_field(field))
    throw ApiError(404, "dataset " + reader_.dir().string() + " has no field '" + field + "'");
  read_offsets_locked();
  std::vector<float> values;
  values.reserve(offsets_.back());
  for (std::size_t s = 0; s < reader_.shards().size(); ++s) {
    if (damaged_[s]) continue;
    const auto loaded = reader_.load(reader_.shards()[s], {field});
    if (loaded.damaged_file) {  // damaged in this field only: its rows are unknown, so NaN
      values.insert(values.end(), offsets_[s + 1] - offsets_[s], NAN);
      continue;
    }
    const NpyArray& a = loaded.arrays.at(field);
    if (!is_scalar_per_datapoint(a))
      throw ApiError(400, "field '" + field + "' holds more than one value per datapoint");
    const std::vector<double> v = npy_as_doubles(a);
    if (v.size() != offsets_[s + 1] - offsets_[s])
      throw ApiError(400, "field '" + field + "': shard " + std::to_string(shard_number(s)) +
                              " has another row count than its other fields");
    for (const double x : v) values.push_back(static_cast<float>(x));
  }
  return columns_.emplace(field, std::move(values)).first->second;
}

int DatasetView::shard_number(std::size_t s) const { return reader_.shards()[s].number; }

const std::vector<float>& DatasetView::column(const std::string& field) {
  std::lock_guard lock(mutex_);
  return column_locked(field);
}

std::size_t DatasetView::rows() {
  std::lock_guard lock(mutex_);
  read_offsets_locked();
  return offsets_.back();
}

std::size_t DatasetView::damaged_shards() {
  std::lock_guard lock(mutex_);
  read_offsets_locked();
  return static_cast<std::size_t>(std::count(damaged_.begin(), damaged_.end(), true));
}

std::vector<std::uint8_t> DatasetView::collisions() {
  std::lock_guard lock(mutex_);
  if (!reader_.has_field("collision_free")) return {};
  const std::vector<float>& free = column_locked("collision_free");
  std::vector<std::uint8_t> collided(free.size());
  for (std::size_t i = 0; i < free.size(); ++i) collided[i] = free[i] == 0.0f;
  return collided;
}

std::pair<int, std::size_t> DatasetView::locate(std::size_t index) {
  std::lock_guard lock(mutex_);
  read_offsets_locked();
  if (index >= offsets_.back())
    throw ApiError(404, "datapoint " + std::to_string(index) + ": the dataset has " +
                            std::to_string(offsets_.back()));
  const auto s = static_cast<std::size_t>(
      std::upper_bound(offsets_.begin(), offsets_.end(), index) - offsets_.begin() - 1);
  return {shard_number(s), index - offsets_[s]};
}

std::vector<std::pair<int, std::size_t>> DatasetView::shard_rows() {
  std::lock_guard lock(mutex_);
  read_offsets_locked();
  std::vector<std::pair<int, std::size_t>> out;
  for (std::size_t s = 0; s < reader_.shards().size(); ++s)
    if (!damaged_[s]) out.emplace_back(shard_number(s), offsets_[s + 1] - offsets_[s]);
  return out;
}

std::optional<std::size_t> DatasetView::index_of(int shard, std::size_t row) {
  std::lock_guard lock(mutex_);
  read_offsets_locked();
  for (std::size_t s = 0; s < reader_.shards().size(); ++s)
    if (reader_.shards()[s].number == shard)
      return !damaged_[s] && row < offsets_[s + 1] - offsets_[s]
                 ? std::optional<std::size_t>(offsets_[s] + row)
                 : std::nullopt;
  return std::nullopt;
}

cv::Mat DatasetView::image(std::size_t index, const std::string& field) {
  if (!reader_.has_field(field))
    throw ApiError(404, "dataset " + reader_.dir().string() + " has no field '" + field + "'");
  const auto [number, row] = locate(index);
  std::lock_guard lock(mutex_);
  const std::string key = field + "/" + std::to_string(number);
  auto found = std::find_if(images_.begin(), images_.end(),
                            [&](const auto& entry) { return entry.first == key; });
  if (found == images_.end()) {
    // The shard's number by copy: clang 14 (the fuzz build's) cannot capture a binding.
    const auto shard =
        std::find_if(reader_.shards().begin(), reader_.shards().end(),
                     [number = number](const auto& s) { return s.number == number; });
    auto loaded = reader_.load(*shard, {field});
    if (loaded.damaged_file)
      throw ApiError(404, loaded.damaged_file->string() + ": " + loaded.damage);
    images_.emplace_front(key, std::move(loaded.arrays.at(field)));
    if (images_.size() > kImageShardsKept) images_.pop_back();
    found = images_.begin();
  } else {
    images_.splice(images_.begin(), images_, found);
    found = images_.begin();
  }
  try {
    return sessions::datapoint_image(found->second, row,
                                     field + " of shard " + std::to_string(number));
  } catch (const Error& e) {
    throw ApiError(400, e.what());
  }
}

std::shared_ptr<const DatasetView::Binned> DatasetView::binned(
    const std::string& metric, const sessions::BinOptions& options) {
  const std::string key = metric + "/" + sessions::bin_method_name(options.method) + "/" +
                          std::to_string(options.classes) + "/" + std::to_string(options.threshold);
  const std::vector<std::uint8_t> collided = collisions();
  std::lock_guard lock(mutex_);
  for (auto it = binned_.begin(); it != binned_.end(); ++it)
    if (it->first == key) {
      binned_.splice(binned_.begin(), binned_, it);
      return binned_.front().second;
    }
  const std::vector<float>& values = column_locked(metric);
  const sessions::MetricColumn column{std::span<const float>(values), collided};
  auto b = std::make_shared<Binned>();
  try {
    b->binning = sessions::bin_metric(column, options, "metric " + metric);
  } catch (const Error& e) {
    throw ApiError(400, e.what());
  }
  b->labels = sessions::label_values(b->binning, column);
  RandomStream random(0);
  b->stability = sessions::edge_stability(column, options, b->binning, random, 10, 20000);
  binned_.emplace_front(key, std::move(b));
  if (binned_.size() > kBinningsKept) binned_.pop_back();
  return binned_.front().second;
}

}  // namespace graspscope::serve
