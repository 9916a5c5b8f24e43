#include "graspscope/sessions/tensor_dataset.hpp"

#include <gtest/gtest.h>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

// Datapoint i carries values computed from i, so numpy can check every one exactly.
GraspDatapoint datapoint(int i) {
  GraspDatapoint d;
  d.depth_crop = cv::Mat(32, 32, CV_32FC1);
  for (int r = 0; r < 32; ++r) {
    for (int c = 0; c < 32; ++c)
      d.depth_crop.at<float>(r, c) =
          0.5f + 0.001f * static_cast<float>(i) + 0.0001f * static_cast<float>(r * 32 + c);
  }
  d.mask_crop = cv::Mat(32, 32, CV_8UC1, cv::Scalar(i % 251));
  for (int k = 0; k < 7; ++k) d.hand_pose[k] = i + 0.125 * k;
  d.collision_free = i % 3 != 0;
  d.object_label = static_cast<std::uint32_t>(i / 100);
  d.pose_label = static_cast<std::uint32_t>(i % 7);
  d.image_label = static_cast<std::uint32_t>(i / 10);
  d.camera_pose = render::look_at({0, 0, 0.7}, Eigen::Vector3d::Zero());
  d.metrics["robust_ferrari_canny"] = 0.001 * i;
  return d;
}

TEST(TensorDataset, DexNetShardsThatNumpyReadsBack) {
  testing::ScratchDir dir;
  TensorDatasetWriter writer(dir / "ds", {"robust_ferrari_canny"}, 32, 1000);
  for (int i = 0; i < 2500; ++i) writer.add(datapoint(i));
  EXPECT_EQ(writer.finish(), 2500u);
  const auto result = testing::run_python(R"(
import sys, json, numpy as np
root = sys.argv[1]
def field(name):
    return [np.load("%s/tensors/%s_%05d.npz" % (root, name, s))["arr_0"] for s in range(3)]
d = field("depth_ims_tf_table")
assert [x.shape for x in d] == [(1000, 32, 32, 1), (1000, 32, 32, 1), (500, 32, 32, 1)], [x.shape for x in d]
d = np.concatenate(d)
assert d.dtype == np.float32
i = np.arange(2500, dtype=np.float32)[:, None, None, None]
rc = np.arange(1024, dtype=np.float32).reshape(1, 32, 32, 1)
assert np.array_equal(d, np.float32(0.5) + np.float32(0.001) * i + np.float32(0.0001) * rc)
m = np.concatenate(field("obj_masks"))
assert m.dtype == np.uint8 and m.shape == (2500, 32, 32, 1) and np.array_equal(m[:, 0, 0, 0], np.arange(2500) % 251)
h = np.concatenate(field("hand_poses"))
assert h.dtype == np.float32 and h.shape == (2500, 7)
assert np.array_equal(h, (np.arange(2500)[:, None] + 0.125 * np.arange(7)[None, :]).astype(np.float32))
cf = np.concatenate(field("collision_free"))
assert cf.dtype == np.uint32 and np.array_equal(cf, (np.arange(2500) % 3 != 0).astype(np.uint32))
for name, expected in [("obj_labels", np.arange(2500) // 100), ("pose_labels", np.arange(2500) % 7), ("image_labels", np.arange(2500) // 10)]:
    v = np.concatenate(field(name)); assert v.dtype == np.uint32 and np.array_equal(v, expected), name
k = np.concatenate(field("camera_intrs")); assert k.shape == (2500, 4) and np.array_equal(k[0], np.float32([525, 525, 319.5, 239.5]))
p = np.concatenate(field("camera_poses")); assert p.shape == (2500, 7)
# A camera looking straight down: the rotation diag(1, -1, -1) is a half turn about x, whose
# quaternion (w, x, y, z) is (0, +-1, 0, 0).
assert np.allclose(p[:, :3], [0, 0, 0.7]) and np.allclose(np.abs(p[:, 3:]), [0, 1, 0, 0], atol=1e-6), p[0]
assert np.array_equal(k, np.tile(np.float32([525, 525, 319.5, 239.5]), (2500, 1)))
q = np.concatenate(field("robust_ferrari_canny"))
assert q.dtype == np.float32 and np.array_equal(q, np.where(np.arange(2500) % 3 != 0, 0.001 * np.arange(2500), 0).astype(np.float32))
cfg = json.load(open(root + "/config.json"))
assert cfg["datapoints_per_file"] == 1000 and cfg["num_datapoints"] == 2500
assert cfg["fields"]["hand_poses"]["dtype"] == "float32" and cfg["fields"]["obj_masks"]["dtype"] == "uint8"
print("ok")
)",
                                          testing::shell_quote((dir / "ds").string()));
  EXPECT_EQ(result.out, "ok\n") << result.err;
}

TEST(TensorDataset, BadDatapointsAreErrors) {
  testing::ScratchDir dir;
  TensorDatasetWriter writer(dir / "ds", {"robust_ferrari_canny"});
  GraspDatapoint small = datapoint(1);
  small.depth_crop = cv::Mat(16, 16, CV_32FC1, cv::Scalar(0.5));
  EXPECT_THROW(writer.add(small), Error);
  GraspDatapoint no_metric = datapoint(1);
  no_metric.metrics.clear();
  EXPECT_THROW(writer.add(no_metric), Error);
  GraspDatapoint nan_metric = datapoint(1);
  nan_metric.metrics["robust_ferrari_canny"] = std::nan("");
  EXPECT_THROW(writer.add(nan_metric), Error);
  EXPECT_THROW(TensorDatasetWriter(dir / "x", {"hand_poses"}), Error);
  EXPECT_EQ(writer.size(), 0u);
}

}  // namespace
}  // namespace graspscope::sessions
