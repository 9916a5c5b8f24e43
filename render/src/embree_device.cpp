#include "embree_device.hpp"

#include <string>

#include "graspscope/core/error.hpp"

namespace graspscope::render {

RTCDevice embree_device() {
  static const RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("verbose=0");
    GS_CHECK(d != nullptr, "Embree could not start: " + std::to_string(rtcGetDeviceError(nullptr)));
    return d;
  }();
  return device;
}

}  // namespace graspscope::render
