// The network scorer (thesis section 5.2): a GQ-CNN-style ONNX model, run on the CPU through
// OpenCV's DNN module, turns aligned depth crops and grasp depths into a quality distribution
// over K classes per grasp.
#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/grasp_quality.hpp"

namespace graspscope::sessions {

// The network's crop: kNetworkCropSize x kNetworkCropSize float32 metres (CropOptions'
// output_size).
inline constexpr int kNetworkCropSize = 32;

enum class ImageLayout {
  kNchw,  // image input [N, 1, 32, 32]
  kNhwc,  // image input [N, 32, 32, 1], as TensorFlow-trained GQ-CNNs take it
};

struct GRASPSCOPE_SESSIONS_API NetworkOptions {
  std::string image_input = "depth_image";  // the model's depth-crop input
  std::string pose_input = "grasp_depth";   // its [N, 1] grasp-depth input; empty: none
  ImageLayout layout = ImageLayout::kNchw;
  // Each input is fed as (x - mean) / std, x in metres: the statistics the model was trained
  // with.
  double image_mean = 0.0;
  double image_std = 1.0;
  double pose_mean = 0.0;
  double pose_std = 1.0;
  // Logits (soft-max applied, eq. 5.1), or probabilities from the model's own soft-max.
  ModelOutputs output = ModelOutputs::kLogits;
  int batch_size = 64;  // grasps per forward pass

  // Error naming source when an input name is missing or repeated, a mean is not finite, or a
  // std or the batch size is not positive.
  void validate(const std::string& source) const;
};

// Loads the model and runs one forward pass on a dummy batch, so that a model that does not
// match the options (input names, input shapes, output shape) fails here with an Error naming
// the model file, not in the middle of a run. score() may be called from several threads; the
// calls take turns on the one network.
class GRASPSCOPE_SESSIONS_API NetworkScorer {
 public:
  NetworkScorer(std::filesystem::path model_path, NetworkOptions options = {});
  ~NetworkScorer();
  NetworkScorer(NetworkScorer&&) noexcept;
  NetworkScorer& operator=(NetworkScorer&&) noexcept;

  // One Quality per crop. crops: 32 x 32 CV_32FC1 metres (crop_grasp's depth); grasp_depths:
  // metres, one per crop (ignored, and may be empty, when the model has no pose input). Error
  // naming the model file for a crop of another size or type, an output that is not finite, or
  // (with kProbabilities) a negative or all-zero output.
  std::vector<Quality> score(const std::vector<cv::Mat>& crops,
                             const std::vector<double>& grasp_depths) const;

  // K: 2 for a binary GQ-CNN (z = {0, 1}, so E = p(positive)), K >= 3 for z_k = k / (K - 1).
  int classes() const;
  const std::filesystem::path& model_path() const;
  const NetworkOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspscope::sessions
