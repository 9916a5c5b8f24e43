// The ray-cast back end: one primary ray per pixel through the camera's K into Embree BVHs of the
// scene's meshes (built once per mesh and reused across frames), 4 x 2 pixel packets on all
// cores; depth refined in double precision on the plane of the triangle hit, the table plane
// intersected exactly, colour shaded as the OpenGL back ends shade it. Needs no OpenGL.
#pragma once

#include <memory>

#include "graspscope/render/renderer.hpp"

namespace graspscope::render {

std::unique_ptr<Renderer> make_raycast_renderer();

}  // namespace graspscope::render
