#include "graspscope/render/camera_json.hpp"

#include "graspscope/core/error.hpp"
#include "graspscope/core/input_bounds.hpp"

namespace graspscope::render {

nlohmann::json transform_json(const Eigen::Isometry3d& transform) {
  const Eigen::Matrix4d& m = transform.matrix();
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

nlohmann::json transform_json(const RigidTransform& transform) {
  return transform_json(transform.isometry());
}

RigidTransform transform_from_json(const nlohmann::json& j, const std::string& source,
                                   const std::string& from_frame, const std::string& to_frame) {
  auto fail = [&] { throw Error(source + ": expected a 4 x 4 rigid transform (rows)"); };
  if (!j.is_array() || j.size() != 4) fail();
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    if (!j[r].is_array() || j[r].size() != 4) fail();
    for (int c = 0; c < 4; ++c) {
      if (!j[r][c].is_number()) fail();
      m(r, c) = j[r][c].get<double>();
    }
  }
  RigidTransform t;
  t.rotation = m.topLeftCorner<3, 3>();
  t.translation = m.topRightCorner<3, 1>();
  t.from_frame = from_frame;
  t.to_frame = to_frame;
  if (!m.allFinite() ||
      (t.rotation * t.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      t.rotation.determinant() < 0)
    throw Error(source + ": the rotation is not a proper rotation matrix");
  if (t.translation.cwiseAbs().maxCoeff() > kMaxMetres)
    throw Error(source + ": the translation must be within +-1000 m on each axis");
  return t;
}

nlohmann::json camera_json(const CameraIntrinsics& intrinsics, const RigidTransform& pose) {
  return {{"intrinsics", intrinsics_json(intrinsics)},
          {"pose_camera_to_world", transform_json(pose)}};
}

CameraView camera_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object() || !j.contains("intrinsics") || !j.contains("pose_camera_to_world"))
    throw Error(source + ": camera must hold intrinsics and pose_camera_to_world");
  CameraView view;
  view.intrinsics = intrinsics_from_json(j["intrinsics"], source + ": camera.intrinsics");
  view.pose =
      transform_from_json(j["pose_camera_to_world"], source + ": camera.pose_camera_to_world",
                          view.intrinsics.frame, "world");
  return view;
}

}  // namespace graspscope::render
