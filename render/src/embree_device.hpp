// The process's one Embree device, shared by the contact ray caster and the ray-cast back end
// (Embree shares a device between threads).
#pragma once

#include <embree3/rtcore.h>

namespace graspscope::render {

RTCDevice embree_device();

}  // namespace graspscope::render
