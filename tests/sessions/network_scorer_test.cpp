#include "graspscope/sessions/network_scorer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

namespace fs = std::filesystem;

fs::path script() { return testing::source_dir() / "tests/sessions/make_quality_model.py"; }

testing::CommandResult run_script(const std::string& arguments) {
  return testing::run_command("/usr/bin/python3 " + testing::shell_quote(script().string()) + " " +
                              arguments);
}

// Depth crops about 0.5 - 0.8 m: a table plane with a box-shaped object and pixel noise.
std::vector<cv::Mat> random_crops(int count, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> base(0.6f, 0.75f), noise(-0.003f, 0.003f);
  std::uniform_int_distribution<int> corner(4, 16), side(6, 14);
  std::vector<cv::Mat> crops;
  for (int i = 0; i < count; ++i) {
    cv::Mat crop(kNetworkCropSize, kNetworkCropSize, CV_32FC1);
    const float table = base(random);
    const int x = corner(random), y = corner(random), w = side(random), h = side(random);
    for (int r = 0; r < crop.rows; ++r) {
      for (int c = 0; c < crop.cols; ++c) {
        const bool object = c >= x && c < x + w && r >= y && r < y + h;
        crop.at<float>(r, c) = table - (object ? 0.08f : 0.0f) + noise(random);
      }
    }
    crops.push_back(crop);
  }
  return crops;
}

std::vector<double> random_depths(int count, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> depth(0.5, 0.8);
  std::vector<double> depths(count);
  for (double& d : depths) d = depth(random);
  return depths;
}

// The error's message, which must be one line starting "PATH: ".
std::string error_message(const fs::path& model, const NetworkOptions& options) {
  try {
    NetworkScorer scorer(model, options);
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(model.string() + ": ", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << model << ": loaded without an error";
  return "";
}

class NetworkScorerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<testing::ScratchDir>();
    const auto made = run_script("models " + testing::shell_quote(dir_->path().string()));
    ASSERT_EQ(made.exit_code, 0) << made.err;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path model(const std::string& kind) { return dir_->path() / (kind + ".onnx"); }

  // numpy's p_0 .. p_{K-1}, E for each grasp, from the script's float64 evaluation of kind.
  static std::vector<std::vector<double>> reference(const std::string& kind,
                                                    const std::vector<cv::Mat>& crops,
                                                    const std::vector<double>& depths,
                                                    const NetworkOptions& o) {
    const testing::ScratchDir io;
    std::vector<float> pixels;
    for (const cv::Mat& crop : crops)
      pixels.insert(pixels.end(), crop.begin<float>(), crop.end<float>());
    const std::size_t n = crops.size(), side = kNetworkCropSize;
    write_npy(io / "crops.npy", NpyType::kFloat32, {n, side, side}, pixels.data());
    std::vector<double> d = depths;
    d.resize(n, 0.0);  // an image-only model ignores them
    write_npy(io / "depths.npy", NpyType::kFloat64, {n}, d.data());
    std::string arguments = "reference " + kind;
    for (const char* name : {"crops.npy", "depths.npy", "out.npy"})
      arguments += " " + testing::shell_quote((io / name).string());
    std::ostringstream statistics;
    statistics.precision(17);
    for (double v : {o.image_mean, o.image_std, o.pose_mean, o.pose_std}) statistics << " " << v;
    arguments += statistics.str();
    const auto result = run_script(arguments);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    const NpyArray out = read_npy(io / "out.npy");
    EXPECT_EQ(out.type, NpyType::kFloat64);
    EXPECT_EQ(out.shape.size(), 2u);
    EXPECT_EQ(out.shape[0], n);
    const auto values = out.values<double>();
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < n; ++i)
      rows.emplace_back(values.begin() + i * out.shape[1], values.begin() + (i + 1) * out.shape[1]);
    return rows;
  }

  static void expect_matches(const std::vector<Quality>& qualities,
                             const std::vector<std::vector<double>>& expected, int classes) {
    ASSERT_EQ(qualities.size(), expected.size());
    for (std::size_t i = 0; i < qualities.size(); ++i) {
      const Quality& q = qualities[i];
      ASSERT_EQ(q.p.size(), static_cast<std::size_t>(classes));
      ASSERT_EQ(expected[i].size(), static_cast<std::size_t>(classes + 1));
      for (int k = 0; k < classes; ++k) EXPECT_NEAR(q.p[k], expected[i][k], 1e-5) << i << " " << k;
      EXPECT_NEAR(q.expected, expected[i][classes], 1e-5) << i;
    }
  }

  static std::unique_ptr<testing::ScratchDir> dir_;
};

std::unique_ptr<testing::ScratchDir> NetworkScorerTest::dir_;

NetworkOptions thesis_options() {
  NetworkOptions o;
  o.image_mean = 0.65;
  o.image_std = 0.05;
  o.pose_mean = 0.65;
  o.pose_std = 0.1;
  return o;
}

TEST_F(NetworkScorerTest, SixClassModelMatchesNumpy) {
  const NetworkOptions o = thesis_options();
  const NetworkScorer scorer(model("six"), o);
  EXPECT_EQ(scorer.classes(), 6);
  EXPECT_EQ(scorer.model_path(), model("six"));
  const auto crops = random_crops(9, 1);
  const auto depths = random_depths(9, 2);
  const auto qualities = scorer.score(crops, depths);
  expect_matches(qualities, reference("six", crops, depths, o), 6);
  // The weights spread the grasps over several classes, so the check is not of one corner.
  double lowest = 1, highest = 0;
  for (const Quality& q : qualities) {
    lowest = std::min(lowest, q.expected);
    highest = std::max(highest, q.expected);
  }
  EXPECT_GT(highest - lowest, 0.05);
}

TEST_F(NetworkScorerTest, BinaryProbabilityModelMatchesNumpy) {
  NetworkOptions o = thesis_options();
  o.output = ModelOutputs::kProbabilities;
  const NetworkScorer scorer(model("binary"), o);
  EXPECT_EQ(scorer.classes(), 2);
  const auto crops = random_crops(6, 3);
  const auto depths = random_depths(6, 4);
  const auto qualities = scorer.score(crops, depths);
  expect_matches(qualities, reference("binary", crops, depths, o), 2);
  for (const Quality& q : qualities) EXPECT_DOUBLE_EQ(q.expected, q.p[1]);  // E = p(positive)
}

TEST_F(NetworkScorerTest, NhwcImageOnlyModelMatchesNumpy) {
  NetworkOptions o;
  o.layout = ImageLayout::kNhwc;
  o.pose_input = "";
  o.image_mean = 0.7;
  o.image_std = 0.02;
  const NetworkScorer scorer(model("nhwc"), o);
  EXPECT_EQ(scorer.classes(), 3);
  const auto crops = random_crops(5, 5);
  const auto qualities = scorer.score(crops, {});
  expect_matches(qualities, reference("nhwc", crops, {}, o), 3);
}

TEST_F(NetworkScorerTest, BatchSizeDoesNotChangeScores) {
  NetworkOptions o = thesis_options();
  const auto crops = random_crops(7, 6);
  const auto depths = random_depths(7, 7);
  const auto whole = NetworkScorer(model("six"), o).score(crops, depths);
  o.batch_size = 3;  // batches of 3, 3 and 1
  const auto batched = NetworkScorer(model("six"), o).score(crops, depths);
  ASSERT_EQ(whole.size(), 7u);
  ASSERT_EQ(batched.size(), 7u);
  for (std::size_t i = 0; i < whole.size(); ++i) {
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(batched[i].p[k], whole[i].p[k], 1e-12) << i;
    EXPECT_EQ(batched[i].most_likely, whole[i].most_likely);
  }
  EXPECT_TRUE(NetworkScorer(model("six"), o).score({}, {}).empty());
}

TEST_F(NetworkScorerTest, MissingFileIsAnError) {
  const fs::path missing = dir_->path() / "missing.onnx";
  testing::expect_file_error([&] { NetworkScorer scorer(missing); }, missing, "no such");
}

TEST_F(NetworkScorerTest, TextFileIsNotAModel) {
  const fs::path text = dir_->path() / "notes.onnx";
  testing::write_text(text, "this is a text file, not a network\n");
  testing::expect_file_error([&] { NetworkScorer scorer(text); }, text, "not an ONNX model");
}

TEST_F(NetworkScorerTest, ModelOpenCvCannotImportIsAnError) {
  const std::string what = error_message(model("unsupported"), NetworkOptions{});
  EXPECT_NE(what.find("OpenCV cannot import the model"), std::string::npos) << what;
  EXPECT_NE(what.find("Mystery"), std::string::npos) << what;
  EXPECT_EQ(what.find("in function"), std::string::npos) << what;  // OpenCV's locations left out
}

// OpenCV 4.6 cannot import this graph with a named batch dimension; the message says so.
TEST_F(NetworkScorerTest, NamedBatchModelLoadsOrSaysWhy) {
  try {
    const NetworkScorer scorer(model("named_batch"), thesis_options());
    const auto crops = random_crops(3, 8);
    const auto depths = random_depths(3, 9);
    expect_matches(scorer.score(crops, depths), reference("six", crops, depths, thesis_options()),
                   6);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("its batch dimension is named"), std::string::npos)
        << e.what();
  }
}

TEST_F(NetworkScorerTest, InputNameTheModelLacksIsAnError) {
  const std::string what = error_message(model("renamed"), NetworkOptions{});
  EXPECT_NE(what.find("no input 'depth_image' (image_input)"), std::string::npos) << what;
  EXPECT_NE(what.find("its inputs: 'image', 'grasp_depth'"), std::string::npos) << what;

  NetworkOptions o;
  o.layout = ImageLayout::kNhwc;  // an image-only model asked for a pose input
  const std::string pose = error_message(model("nhwc"), o);
  EXPECT_NE(pose.find("no input 'grasp_depth' (pose_input)"), std::string::npos) << pose;
}

TEST_F(NetworkScorerTest, InputTheOptionsDoNotNameIsAnError) {
  NetworkOptions o;
  o.pose_input = "";
  const std::string what = error_message(model("six"), o);
  EXPECT_NE(what.find("input 'grasp_depth' is not named by the options"), std::string::npos)
      << what;
}

TEST_F(NetworkScorerTest, LayoutTheModelDoesNotTakeIsAnError) {
  NetworkOptions o;
  o.layout = ImageLayout::kNhwc;
  const std::string what = error_message(model("six"), o);
  EXPECT_NE(what.find("'depth_image' has shape [?,1,32,32]"), std::string::npos) << what;
  EXPECT_NE(what.find("[N,32,32,1]"), std::string::npos) << what;
}

TEST_F(NetworkScorerTest, OneOutputModelIsAnError) {
  const std::string what = error_message(model("one_output"), NetworkOptions{});
  EXPECT_NE(what.find("gives 1 value per grasp"), std::string::npos) << what;
}

TEST_F(NetworkScorerTest, OutputRowsMustMatchTheBatch) {
  const std::string what = error_message(model("flat_batch"), NetworkOptions{});
  EXPECT_NE(what.find("output has 1 row for a batch of 2 grasps"), std::string::npos) << what;
}

TEST_F(NetworkScorerTest, LogitsReadAsProbabilitiesAreAnError) {
  NetworkOptions o = thesis_options();
  o.output = ModelOutputs::kProbabilities;
  const NetworkScorer scorer(model("six"), o);  // its logits are negative for some grasps
  EXPECT_THROW(scorer.score(random_crops(9, 1), random_depths(9, 2)), Error);
}

TEST_F(NetworkScorerTest, CropOfAnotherSizeIsAnError) {
  const NetworkScorer scorer(model("six"));
  const std::vector<cv::Mat> crops = {cv::Mat(48, 48, CV_32FC1, cv::Scalar(0.6))};
  try {
    scorer.score(crops, {0.6});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("crop 0 is 48 x 48"), std::string::npos) << e.what();
  }
}

TEST(NetworkScorerOptions, ValidateRejectsBadValues) {
  EXPECT_NO_THROW(NetworkOptions{}.validate("spec.yaml"));
  const auto expect_error = [](NetworkOptions o, const std::string& key) {
    try {
      o.validate("spec.yaml");
      ADD_FAILURE() << key << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("spec.yaml: " + key, 0), 0u) << e.what();
    }
  };
  NetworkOptions o;
  o.image_std = 0;
  expect_error(o, "image_std");
  o = {};
  o.pose_std = -1;
  expect_error(o, "pose_std");
  o = {};
  o.image_mean = std::nan("");
  expect_error(o, "image_mean");
  o = {};
  o.batch_size = 0;
  expect_error(o, "batch_size");
  o = {};
  o.image_input = "";
  expect_error(o, "image_input");
}

}  // namespace
}  // namespace graspscope::sessions
