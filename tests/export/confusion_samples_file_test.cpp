// samples.npz of a confusion folder: written, read back the same, and read by numpy as its doc
// says.
#include "graspscope/export/confusion_samples_file.hpp"

#include <gtest/gtest.h>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npz.hpp"
#include "test_support.hpp"

namespace graspscope::exporting {
namespace {

TEST(ConfusionSamplesFile, RoundTripsAndNumpyReadsIt) {
  testing::ScratchDir dir;
  sessions::ClassPredictions a, b;
  a.classes = b.classes = 3;
  a.truth = b.truth = {0, 1, 2, 2};
  a.predicted = {0, 2, 2, 1};
  b.predicted = {1, 1, 2, 0};
  a.probabilities = {{0.8, 0.1, 0.1}, {0.2, 0.3, 0.5}, {0.0, 0.1, 0.9}, {0.1, 0.6, 0.3}};
  const ConfusionSamples s = confusion_samples({a, b}, {10, 11, 12, 40}, dir / "dataset");
  EXPECT_FALSE(s.probabilities);  // b has none
  write_confusion_samples(s, dir / "samples.npz");
  const ConfusionSamples back = read_confusion_samples(dir / "samples.npz");
  EXPECT_EQ(back.classes, 3);
  EXPECT_EQ(back.truth, a.truth);
  EXPECT_EQ(back.predicted, (std::vector<std::vector<int>>{a.predicted, b.predicted}));
  EXPECT_EQ(back.ids, (std::vector<std::int64_t>{10, 11, 12, 40}));
  EXPECT_EQ(back.dataset, dir / "dataset");

  const ConfusionSamples one = confusion_samples({a}, {}, std::nullopt);
  write_confusion_samples(one, dir / "one.npz");
  EXPECT_EQ(*read_confusion_samples(dir / "one.npz").probabilities,
            (std::vector<std::vector<std::vector<double>>>{*a.probabilities}));
  const auto numpy = testing::run_python(
      "import sys, numpy as np\n"
      "z = np.load(sys.argv[1])\n"
      "print(int(z['classes'][0]), z['truth'].tolist(), z['predicted'].shape, "
      "round(float(z['probabilities'][0, 3, 1]), 3), sorted(z.files))\n",
      testing::quoted(dir / "one.npz"));
  ASSERT_EQ(numpy.exit_code, 0) << numpy.err;
  EXPECT_EQ(numpy.out,
            "3 [0, 1, 2, 2] (1, 4) 0.6 ['classes', 'predicted', 'probabilities', 'truth']\n");
}

TEST(ConfusionSamplesFile, RefusesAClassOutsideK) {
  testing::ScratchDir dir;
  const std::int32_t k = 2, truth[] = {0, 5}, predicted[] = {0, 1};
  write_npz(dir / "bad.npz", {{"classes", make_npy(NpyType::kInt32, {1}, &k)},
                              {"truth", make_npy(NpyType::kInt32, {2}, truth)},
                              {"predicted", make_npy(NpyType::kInt32, {1, 2}, predicted)}});
  testing::expect_file_error([&] { read_confusion_samples(dir / "bad.npz"); }, dir / "bad.npz",
                             "class id outside 0 .. 1");
  write_npz(dir / "none.npz", {{"truth", make_npy(NpyType::kInt32, {2}, truth)}});
  testing::expect_file_error([&] { read_confusion_samples(dir / "none.npz"); }, dir / "none.npz",
                             "no member classes");
}

}  // namespace
}  // namespace graspscope::exporting
