// Which sampler proposes grasps: gqcnn's antipodal sampler (grasps on edges with opposed normals),
// or grasps spread uniformly over the image, on and off the objects (uniform_sampler.hpp).
#pragma once

#include <string>

#include "graspscope/sessions/export.hpp"
namespace graspscope::sessions {

enum class SamplerKind { kAntipodal, kUniform };
GRASPSCOPE_SESSIONS_API const char* sampler_kind_name(SamplerKind kind);  // "antipodal", "uniform"
// Error naming source unless text is one of the names.
GRASPSCOPE_SESSIONS_API SamplerKind parse_sampler_kind(const std::string& text,
                                                       const std::string& source);

}  // namespace graspscope::sessions
