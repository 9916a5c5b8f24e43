#include "graspscope/sessions/tensor_dataset.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/npz.hpp"

namespace graspscope::sessions {
namespace fs = std::filesystem;
namespace {

constexpr const char* kLabelFields[] = {"collision_free", "obj_labels", "pose_labels",
                                        "image_labels"};

std::string shard_name(const std::string& field, int shard) {
  char name[128];
  std::snprintf(name, sizeof name, "%s_%05d.npz", field.c_str(), shard);
  return name;
}

}  // namespace

TensorDatasetWriter::TensorDatasetWriter(fs::path dir, std::vector<std::string> metric_names,
                                         int crop_size, int datapoints_per_shard)
    : dir_(std::move(dir)),
      metric_names_(std::move(metric_names)),
      crop_size_(crop_size),
      per_shard_(datapoints_per_shard) {
  GS_CHECK(crop_size_ > 0 && per_shard_ > 0, "crop size and shard size must be positive");
  for (const auto& name : metric_names_) {
    const bool taken =
        name == "depth_ims_tf_table" || name == "hand_poses" || name == "obj_masks" ||
        name == "camera_intrs" || name == "camera_poses" ||
        std::find(std::begin(kLabelFields), std::end(kLabelFields), name) != std::end(kLabelFields);
    if (taken || name.empty() || name.find_first_of("/\\. ") != std::string::npos)
      throw Error(dir_.string() + ": '" + name + "' cannot be a metric field name");
  }
}

void TensorDatasetWriter::add(const GraspDatapoint& d) {
  const std::string where = dir_.string() + ": datapoint " + std::to_string(count_);
  if (d.depth_crop.type() != CV_32FC1 || d.depth_crop.rows != crop_size_ ||
      d.depth_crop.cols != crop_size_)
    throw Error(where + ": the depth crop must be float32 " + std::to_string(crop_size_) + " x " +
                std::to_string(crop_size_));
  if (!d.mask_crop.empty() &&
      (d.mask_crop.type() != CV_8UC1 || d.mask_crop.size() != d.depth_crop.size()))
    throw Error(where + ": the mask crop must be uint8 and the size of the depth crop");
  for (const auto& name : metric_names_) {
    const auto it = d.metrics.find(name);
    if (it == d.metrics.end()) throw Error(where + ": metric '" + name + "' is missing");
    if (!std::isfinite(it->second)) throw Error(where + ": metric '" + name + "' is not finite");
  }
  auto& depth = floats_["depth_ims_tf_table"];
  for (int r = 0; r < crop_size_; ++r) {
    const float* row = d.depth_crop.ptr<float>(r);
    depth.insert(depth.end(), row, row + crop_size_);
  }
  for (int r = 0; r < crop_size_; ++r) {
    for (int c = 0; c < crop_size_; ++c)
      masks_.push_back(d.mask_crop.empty() ? 0 : d.mask_crop.at<std::uint8_t>(r, c));
  }
  auto& hand = floats_["hand_poses"];
  for (int i = 0; i < 7; ++i) hand.push_back(static_cast<float>(d.hand_pose[i]));
  auto& intr = floats_["camera_intrs"];
  for (double v : {d.intrinsics.fx, d.intrinsics.fy, d.intrinsics.cx, d.intrinsics.cy})
    intr.push_back(static_cast<float>(v));
  const Eigen::Quaterniond q(d.camera_pose.rotation);
  auto& pose = floats_["camera_poses"];
  for (double v : {d.camera_pose.translation.x(), d.camera_pose.translation.y(),
                   d.camera_pose.translation.z(), q.w(), q.x(), q.y(), q.z()})
    pose.push_back(static_cast<float>(v));
  labels_["collision_free"].push_back(d.collision_free ? 1u : 0u);
  labels_["obj_labels"].push_back(d.object_label);
  labels_["pose_labels"].push_back(d.pose_label);
  labels_["image_labels"].push_back(d.image_label);
  for (const auto& name : metric_names_) {
    floats_[name].push_back(d.collision_free ? static_cast<float>(d.metrics.at(name)) : 0.0f);
  }
  ++count_;
  if (++in_shard_ == static_cast<std::size_t>(per_shard_)) flush();
}

void TensorDatasetWriter::flush() {
  if (in_shard_ == 0) return;
  const std::size_t n = in_shard_, s = static_cast<std::size_t>(crop_size_);
  const fs::path tensors = dir_ / "tensors";
  auto write = [&](const std::string& field, NpyArray array) {
    write_npz(tensors / shard_name(field, shard_), {{"arr_0", std::move(array)}});
  };
  write("depth_ims_tf_table",
        make_npy(NpyType::kFloat32, {n, s, s, 1}, floats_["depth_ims_tf_table"].data()));
  write("obj_masks", make_npy(NpyType::kUint8, {n, s, s, 1}, masks_.data()));
  write("hand_poses", make_npy(NpyType::kFloat32, {n, 7}, floats_["hand_poses"].data()));
  write("camera_intrs", make_npy(NpyType::kFloat32, {n, 4}, floats_["camera_intrs"].data()));
  write("camera_poses", make_npy(NpyType::kFloat32, {n, 7}, floats_["camera_poses"].data()));
  for (const char* field : kLabelFields)
    write(field, make_npy(NpyType::kUint32, {n}, labels_[field].data()));
  for (const auto& name : metric_names_)
    write(name, make_npy(NpyType::kFloat32, {n}, floats_[name].data()));
  for (auto& [name, values] : floats_) values.clear();
  for (auto& [name, values] : labels_) values.clear();
  masks_.clear();
  in_shard_ = 0;
  ++shard_;
}

std::size_t TensorDatasetWriter::finish() {
  flush();
  nlohmann::json fields = {
      {"depth_ims_tf_table",
       {{"dtype", "float32"}, {"height", crop_size_}, {"width", crop_size_}, {"channels", 1}}},
      {"obj_masks",
       {{"dtype", "uint8"}, {"height", crop_size_}, {"width", crop_size_}, {"channels", 1}}},
      {"hand_poses", {{"dtype", "float32"}, {"height", 7}}},
      {"camera_intrs", {{"dtype", "float32"}, {"height", 4}}},
      {"camera_poses", {{"dtype", "float32"}, {"height", 7}}}};
  for (const char* field : kLabelFields) fields[field] = {{"dtype", "uint32"}};
  for (const auto& name : metric_names_) fields[name] = {{"dtype", "float32"}};
  write_json_file(
      dir_ / "config.json",
      {{"datapoints_per_file", per_shard_}, {"num_datapoints", count_}, {"fields", fields}});
  return count_;
}

}  // namespace graspscope::sessions
