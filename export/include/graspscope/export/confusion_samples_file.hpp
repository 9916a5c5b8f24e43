// samples.npz of a confusion folder: every sample's true class and each model's prediction
// (with its class probabilities when the model gave them), the samples' datapoint indices and
// the dataset they index, so that a viewer can list any cell's samples without the inputs.
// Members (numpy.load reads them): classes int32 [K]; truth int32 N; predicted int32 M x N;
// probabilities float64 M x N x K (only when every model has them); ids int64 N and dataset uint8
// (the dataset folder's absolute path, UTF-8) when the samples index a dataset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/export/export.hpp"
#include "graspscope/sessions/confusion_metrics.hpp"

namespace graspscope::exporting {

struct ConfusionSamples {
  int classes = 0;
  std::vector<int> truth;
  std::vector<std::vector<int>> predicted;  // per model
  // per model, per sample, K probabilities
  std::optional<std::vector<std::vector<std::vector<double>>>> probabilities;
  std::vector<std::int64_t> ids;  // empty when the samples index no dataset
  std::optional<std::filesystem::path> dataset;
};

// models: every model's predictions of the same samples (the same truth).
GRASPSCOPE_EXPORT_API ConfusionSamples confusion_samples(
    const std::vector<sessions::ClassPredictions>& models, const std::vector<double>& ids,
    const std::optional<std::filesystem::path>& dataset);

GRASPSCOPE_EXPORT_API void write_confusion_samples(const ConfusionSamples& samples,
                                                   const std::filesystem::path& path);
// Error naming the file and the member when one is missing or has another type or shape.
GRASPSCOPE_EXPORT_API ConfusionSamples read_confusion_samples(const std::filesystem::path& path);

}  // namespace graspscope::exporting
