// The inputs of `confusion`: true class ids, and a model's predictions as class ids or as
// per-class probabilities or logits (one row per sample: the argmax is the prediction; logits
// are soft-maxed for the calibration), from .npy, .npz, .csv or .txt files (numeric_file.hpp).
#pragma once

#include <filesystem>
#include <optional>

#include "graspscope/export/export.hpp"
#include "graspscope/sessions/confusion_metrics.hpp"

namespace graspscope::exporting {

// classes: K, or (unset) the predictions' columns when they are per-class rows, else 6 (the
// thesis's bins). Errors name the file: a value that is not a class id in 0 .. K-1, a
// non-finite probability or logit, rows whose width is not K, or lengths that differ.
GRASPSCOPE_EXPORT_API sessions::ClassPredictions read_class_predictions(
    const std::filesystem::path& truth, const std::filesystem::path& predictions,
    std::optional<int> classes);

}  // namespace graspscope::exporting
