// A Dex-Net tensor dataset as the viewer reads it: lazily. Opening one lists its shards; a
// scalar field is read over every shard the first time it is asked for and kept (4 bytes a
// datapoint); images are read a shard at a time, the last few shards kept. A damaged shard is
// counted and contributes no datapoints. Safe to share between the server's threads.
#pragma once

#include <cstddef>
#include <filesystem>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/sessions/quality_bins.hpp"
#include "graspscope/sessions/tensor_dataset_reader.hpp"

namespace graspscope::serve {

class DatasetView {
 public:
  explicit DatasetView(std::filesystem::path folder);  // Error when it is no tensor dataset

  const std::vector<std::string>& fields() const { return reader_.fields(); }
  std::size_t shards() const { return reader_.shards().size(); }
  // ApiError 404 for a field the dataset lacks, 400 for one that is not one value per datapoint.
  const std::vector<float>& column(const std::string& field);
  std::size_t rows();  // datapoints over the undamaged shards
  std::size_t damaged_shards();
  // The collision flags the audit uses: collision_free == 0 when the dataset has that field,
  // else empty (metric == 0 is a collision).
  std::vector<std::uint8_t> collisions();
  // Datapoint index (over the undamaged shards, in shard order) -> its image, H x W float32.
  cv::Mat image(std::size_t index, const std::string& field);
  // The shard number and row of a datapoint index.
  std::pair<int, std::size_t> locate(std::size_t index);
  // Every undamaged shard's number and rows, in shard order.
  std::vector<std::pair<int, std::size_t>> shard_rows();
  // The datapoint index of a shard's row; nothing when the shard is damaged, gone or shorter.
  std::optional<std::size_t> index_of(int shard, std::size_t row);

  // A binning of the metric with its labels, kept for the last few settings asked.
  struct Binned {
    sessions::Binning binning;
    std::vector<std::int32_t> labels;
    sessions::EdgeStability stability;  // on 10 resamples of 20,000, seed 0
  };
  std::shared_ptr<const Binned> binned(const std::string& metric,
                                       const sessions::BinOptions& options);

 private:
  void read_offsets_locked();
  int shard_number(std::size_t s) const;
  const std::vector<float>& column_locked(const std::string& field);

  std::mutex mutex_;
  sessions::TensorDatasetReader reader_;
  std::map<std::string, std::vector<float>> columns_;
  std::vector<std::size_t> offsets_;  // per shard: its first datapoint index; size shards + 1
  std::vector<bool> damaged_;
  bool have_offsets_ = false;
  std::list<std::pair<std::string, NpyArray>> images_;  // "field/shard" -> array, newest first
  std::list<std::pair<std::string, std::shared_ptr<const Binned>>> binned_;
};

}  // namespace graspscope::serve
