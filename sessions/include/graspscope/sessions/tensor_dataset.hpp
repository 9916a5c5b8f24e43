// Writing Dex-Net 2.0 tensor datasets, the training data of the GQ-CNN family: DIR/tensors/
// <field>_%05d.npz (key arr_0, numpy.savez_compressed style), a fixed number of datapoints per
// shard (the last one shorter), and DIR/config.json describing the fields.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/render/camera_intrinsics.hpp"
#include "graspscope/render/rigid_transform.hpp"
#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

// One grasp with its aligned crop. Fields (shapes per datapoint):
//   depth_ims_tf_table float32 32 x 32 x 1, obj_masks uint8 32 x 32 x 1, hand_poses float32 7,
//   collision_free / obj_labels / pose_labels / image_labels uint32, camera_intrs float32 4
//   (fx, fy, cx, cy), camera_poses float32 7 (T_camera_world: tx, ty, tz, qw, qx, qy, qz), and one
//   float32 field per metric, stored multiplied by collision_free (0 for grasps in collision).
struct GraspDatapoint {
  cv::Mat depth_crop;  // square float32 crop, metres
  cv::Mat mask_crop;   // the same size, uint8 (empty: all zero)
  Eigen::Matrix<double, 7, 1> hand_pose = Eigen::Matrix<double, 7, 1>::Zero();
  bool collision_free = true;
  std::uint32_t object_label = 0, pose_label = 0, image_label = 0;
  render::CameraIntrinsics intrinsics;
  render::RigidTransform camera_pose;
  std::map<std::string, double> metrics;
};

class GRASPSCOPE_SESSIONS_API TensorDatasetWriter {
 public:
  // metric_names: the metric fields every datapoint carries (e.g. "robust_ferrari_canny").
  TensorDatasetWriter(std::filesystem::path dir, std::vector<std::string> metric_names,
                      int crop_size = 32, int datapoints_per_shard = 1000);
  // Error when the crop has the wrong size or type, or a metric is missing or not finite.
  void add(const GraspDatapoint& datapoint);
  // Writes the last (shorter) shard and config.json; returns the number of datapoints.
  std::size_t finish();
  std::size_t size() const { return count_; }

 private:
  void flush();

  std::filesystem::path dir_;
  std::vector<std::string> metric_names_;
  int crop_size_;
  int per_shard_;
  std::size_t count_ = 0;
  int shard_ = 0;
  std::map<std::string, std::vector<float>> floats_;
  std::map<std::string, std::vector<std::uint32_t>> labels_;
  std::vector<std::uint8_t> masks_;
  std::size_t in_shard_ = 0;
};

}  // namespace graspscope::sessions
