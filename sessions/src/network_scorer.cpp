#include "graspscope/sessions/network_scorer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <mutex>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/dnn.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "graspscope/core/error.hpp"
#include "onnx_graph_inputs.hpp"

namespace graspscope::sessions {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& name) { return "'" + name + "'"; }

std::string name_list(const std::vector<GraphInput>& inputs) {
  if (inputs.empty()) return "none";
  std::string list;
  for (const GraphInput& input : inputs) list += (list.empty() ? "" : ", ") + quoted(input.name);
  return list;
}

std::string shape_text(const std::vector<std::int64_t>& dims) {
  std::ostringstream text;
  text << '[';
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (i > 0) text << ',';
    if (dims[i] < 0) {
      text << '?';
    } else {
      text << dims[i];
    }
  }
  text << ']';
  return text.str();
}

// Declared shapes are checked where they are fixed; the batch dimension is never checked
// (exporters write 1, a symbol or nothing for it).
void check_input_shape(const fs::path& path, const GraphInput& input,
                       const std::vector<std::int64_t>& expected,
                       const std::string& expected_text) {
  if (input.elem_type != 0 && input.elem_type != 1)
    throw_file_error(path, "input " + quoted(input.name) + " has ONNX element type " +
                               std::to_string(input.elem_type) + "; the scorer feeds float32");
  if (!input.dims) return;
  bool fits = input.dims->size() == expected.size();
  for (std::size_t i = 1; fits && i < expected.size(); ++i)
    fits = (*input.dims)[i] < 0 || (*input.dims)[i] == expected[i];
  if (!fits)
    throw_file_error(path, "input " + quoted(input.name) + " has shape " + shape_text(*input.dims) +
                               "; the options give it " + expected_text);
}

void check_inputs(const fs::path& path, const std::vector<GraphInput>& inputs,
                  const NetworkOptions& options) {
  const auto find = [&](const std::string& name) {
    return std::find_if(inputs.begin(), inputs.end(),
                        [&](const GraphInput& input) { return input.name == name; });
  };
  const auto image = find(options.image_input);
  if (image == inputs.end())
    throw_file_error(path, "the model has no input " + quoted(options.image_input) +
                               " (image_input); its inputs: " + name_list(inputs));
  const std::int64_t c = kNetworkCropSize;
  if (options.layout == ImageLayout::kNchw) {
    check_input_shape(path, *image, {-1, 1, c, c}, "[N,1,32,32] (layout NCHW)");
  } else {
    check_input_shape(path, *image, {-1, c, c, 1}, "[N,32,32,1] (layout NHWC)");
  }
  if (!options.pose_input.empty()) {
    const auto pose = find(options.pose_input);
    if (pose == inputs.end())
      throw_file_error(path, "the model has no input " + quoted(options.pose_input) +
                                 " (pose_input); its inputs: " + name_list(inputs));
    check_input_shape(path, *pose, {-1, 1}, "[N,1] (pose_input)");
  }
  for (const GraphInput& input : inputs) {
    if (input.name != options.image_input && input.name != options.pose_input)
      throw_file_error(path, "the model's input " + quoted(input.name) +
                                 " is not named by the options (image_input " +
                                 quoted(options.image_input) + ", pose_input " +
                                 quoted(options.pose_input) + ")");
  }
}

// OpenCV's own description, on one short line: its messages span lines and quote the OpenCV
// source files, lines and functions that raised them.
std::string brief(const cv::Exception& e) {
  static const std::regex kLocation(R"(OpenCV\([^)]*\) \S+:\d+: error: \([^)]*\) ?)");
  static const std::regex kFunction(R"( in function '[^']*')");
  std::string text = e.err.empty() ? e.msg : e.err;
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::erase(text, '\r');
  text = std::regex_replace(std::regex_replace(text, kLocation, ""), kFunction, "");
  const auto start = text.find_first_not_of(" >");
  text = start == std::string::npos ? std::string() : text.substr(start);
  while (!text.empty() && (text.back() == ' ' || text.back() == '>')) text.pop_back();
  constexpr std::size_t kMaxLength = 200;
  if (text.size() > kMaxLength) text = text.substr(0, kMaxLength) + "...";
  return text;
}

// OpenCV logs its own ERROR lines while it fails to import or run a model; the scorer reports
// those failures itself, in one line.
class QuietOpenCv {
 public:
  QuietOpenCv()
      : previous_(cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT)) {}
  ~QuietOpenCv() { cv::utils::logging::setLogLevel(previous_); }
  QuietOpenCv(const QuietOpenCv&) = delete;
  QuietOpenCv& operator=(const QuietOpenCv&) = delete;

 private:
  cv::utils::logging::LogLevel previous_;
};

std::string read_model(const fs::path& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error))
    throw_file_error(path, fs::exists(path, error) ? "the network model is not a regular file"
                                                   : "no such network model file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_file_error(path, "cannot open the network model");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw_file_error(path, "cannot read the network model");
  return bytes;
}

void check_finite(double value, const std::string& source, const char* key) {
  if (!std::isfinite(value))
    throw Error(source + ": " + key + " must be a finite number, got " + std::to_string(value));
}

void check_positive(double value, const std::string& source, const char* key) {
  if (!std::isfinite(value) || value <= 0)
    throw Error(source + ": " + key + " must be a positive number, got " + std::to_string(value));
}

}  // namespace

void NetworkOptions::validate(const std::string& source) const {
  if (image_input.empty()) throw Error(source + ": image_input must name the model's image input");
  if (pose_input == image_input)
    throw Error(source + ": image_input and pose_input are both " + quoted(image_input));
  check_finite(image_mean, source, "image_mean");
  check_positive(image_std, source, "image_std");
  check_finite(pose_mean, source, "pose_mean");
  check_positive(pose_std, source, "pose_std");
  if (batch_size <= 0)
    throw Error(source + ": batch_size must be positive, got " + std::to_string(batch_size));
}

struct NetworkScorer::Impl {
  fs::path path;
  NetworkOptions options;
  int classes = 0;
  std::mutex mutex;          // one forward pass at a time: cv::dnn::Net is not thread-safe
  cv::dnn::Net net;          // guarded by mutex
  std::string output_layer;  // the model's one output

  // Feeds image (n crops, already normalised, in the layout's order) and pose (n values) and
  // returns the n x K output. cv::Exception escapes; callers turn it into an Error.
  cv::Mat forward(cv::Mat& image, cv::Mat& pose, int n) {
    net.setInput(image, options.image_input);
    if (!options.pose_input.empty()) net.setInput(pose, options.pose_input);
    cv::Mat out = net.forward(output_layer);
    const int rows = out.dims >= 1 ? out.size[0] : 0;
    if (rows != n)
      throw_file_error(path, "the model's output has " + std::to_string(rows) + " row" +
                                 (rows == 1 ? "" : "s") + " for a batch of " + std::to_string(n) +
                                 " grasps; a quality model gives one row per grasp");
    const int width = static_cast<int>(out.total() / static_cast<std::size_t>(n));
    if (width < 2)
      throw_file_error(path, "the model gives " + std::to_string(width) +
                                 " value per grasp; a quality model gives K >= 2 class "
                                 "values (logits or probabilities)");
    if (classes != 0 && width != classes)
      throw_file_error(path, "the model gave " + std::to_string(classes) + " classes, then " +
                                 std::to_string(width));
    cv::Mat values = out.reshape(1, n);
    if (values.type() != CV_32F) values.convertTo(values, CV_32F);
    return values.clone();  // the network reuses its output memory on the next pass
  }

  static std::vector<int> image_shape(ImageLayout layout, int n) {
    const int c = kNetworkCropSize;
    return layout == ImageLayout::kNchw ? std::vector{n, 1, c, c} : std::vector{n, c, c, 1};
  }
};

NetworkScorer::NetworkScorer(fs::path model_path, NetworkOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.path = std::move(model_path);
  impl.options = std::move(options);
  impl.options.validate(impl.path.string());
  const std::string bytes = read_model(impl.path);
  bool named_batch = false;
  try {
    const std::vector<GraphInput> inputs = graph_inputs(bytes, impl.path);
    check_inputs(impl.path, inputs, impl.options);
    named_batch = std::any_of(inputs.begin(), inputs.end(),
                              [](const GraphInput& input) { return input.named_batch; });
  } catch (const MalformedProto& e) {
    throw_file_error(impl.path,
                     std::string("not an ONNX model (unreadable protobuf: ") + e.what() + ")");
  }
  // OpenCV 4.6 fails on some graphs (Concat, Add of two branches) whose batch dimension is a
  // symbol, and imports and runs them once the dimension is left open.
  const std::string hint =
      named_batch ? " (its batch dimension is named; OpenCV 4.6 may take the model with the "
                    "dim_param cleared)"
                  : "";

  const QuietOpenCv quiet;
  try {
    impl.net = cv::dnn::readNetFromONNX(bytes.data(), bytes.size());
  } catch (const cv::Exception& e) {
    throw_file_error(impl.path, "OpenCV cannot import the model: " + brief(e) + hint);
  }
  if (impl.net.empty()) throw_file_error(impl.path, "OpenCV imported an empty network");
  const std::vector<std::string> outputs = impl.net.getUnconnectedOutLayersNames();
  if (outputs.size() != 1)
    throw_file_error(impl.path, "the model has " + std::to_string(outputs.size()) +
                                    " outputs; the scorer reads one (class logits or "
                                    "probabilities)");
  impl.output_layer = outputs.front();

  // Two dummy grasps, so that a model that folds the batch into one row fails here too.
  const int n = std::min(2, impl.options.batch_size);
  cv::Mat image(Impl::image_shape(impl.options.layout, n), CV_32F, cv::Scalar(0));
  cv::Mat pose(n, 1, CV_32F, cv::Scalar(0));
  try {
    impl.classes = impl.forward(image, pose, n).cols;
  } catch (const cv::Exception& e) {
    const std::string shape =
        impl.options.layout == ImageLayout::kNchw ? "[N,1,32,32]" : "[N,32,32,1]";
    throw_file_error(impl.path, "the model does not run on " + shape + " depth crops" +
                                    (impl.options.pose_input.empty() ? "" : " and [N,1] depths") +
                                    ": " + brief(e) + hint);
  }
}

NetworkScorer::~NetworkScorer() = default;
NetworkScorer::NetworkScorer(NetworkScorer&&) noexcept = default;
NetworkScorer& NetworkScorer::operator=(NetworkScorer&&) noexcept = default;

int NetworkScorer::classes() const { return impl_->classes; }
const fs::path& NetworkScorer::model_path() const { return impl_->path; }
const NetworkOptions& NetworkScorer::options() const { return impl_->options; }

std::vector<Quality> NetworkScorer::score(const std::vector<cv::Mat>& crops,
                                          const std::vector<double>& grasp_depths) const {
  Impl& impl = *impl_;
  const NetworkOptions& o = impl.options;
  const bool with_pose = !o.pose_input.empty();
  GS_CHECK(!with_pose || grasp_depths.size() == crops.size(), "one grasp depth per crop");
  const int pixels = kNetworkCropSize * kNetworkCropSize;
  for (std::size_t i = 0; i < crops.size(); ++i) {
    const cv::Mat& crop = crops[i];
    if (crop.rows != kNetworkCropSize || crop.cols != kNetworkCropSize || crop.type() != CV_32FC1)
      throw_file_error(impl.path, "crop " + std::to_string(i) + " is " + std::to_string(crop.cols) +
                                      " x " + std::to_string(crop.rows) + " of OpenCV type " +
                                      std::to_string(crop.type()) +
                                      "; the model takes 32 x 32 float32 depth crops");
  }

  std::vector<Quality> qualities;
  qualities.reserve(crops.size());
  const std::lock_guard lock(impl.mutex);
  for (std::size_t start = 0; start < crops.size(); start += o.batch_size) {
    const int n = static_cast<int>(std::min<std::size_t>(o.batch_size, crops.size() - start));
    cv::Mat image(Impl::image_shape(o.layout, n), CV_32F);
    cv::Mat pose(n, 1, CV_32F, cv::Scalar(0));
    // With one channel, NCHW and NHWC crops hold the same values in the same order.
    for (int i = 0; i < n; ++i) {
      const cv::Mat& crop = crops[start + i];
      float* dst = image.ptr<float>() + static_cast<std::ptrdiff_t>(i) * pixels;
      for (int r = 0; r < kNetworkCropSize; ++r) {
        const float* row = crop.ptr<float>(r);
        for (int c = 0; c < kNetworkCropSize; ++c)
          *dst++ = static_cast<float>((row[c] - o.image_mean) / o.image_std);
      }
      if (with_pose)
        pose.at<float>(i) =
            static_cast<float>((grasp_depths[start + i] - o.pose_mean) / o.pose_std);
    }
    cv::Mat out;
    try {
      out = impl.forward(image, pose, n);
    } catch (const cv::Exception& e) {
      throw_file_error(impl.path, "the forward pass failed: " + brief(e));
    }
    for (int i = 0; i < n; ++i) {
      const std::size_t grasp = start + i;
      const float* row = out.ptr<float>(i);
      const std::vector<double> values(row, row + out.cols);
      qualities.push_back(quality_from_outputs(
          values, o.output,
          impl.path.string() + ": the output for grasp " + std::to_string(grasp) +
              (o.output == ModelOutputs::kProbabilities ? " (does the model give logits?)" : "")));
    }
  }
  return qualities;
}

}  // namespace graspscope::sessions
