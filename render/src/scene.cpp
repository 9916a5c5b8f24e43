#include "graspscope/render/scene.hpp"

namespace graspscope::render {

RigidTransform top_down_camera(double height) {
  return look_at(Eigen::Vector3d(0, 0, height), Eigen::Vector3d::Zero());
}

}  // namespace graspscope::render
