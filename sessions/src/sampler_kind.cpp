#include "graspscope/sessions/sampler_kind.hpp"

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {

const char* sampler_kind_name(SamplerKind kind) {
  return kind == SamplerKind::kUniform ? "uniform" : "antipodal";
}

SamplerKind parse_sampler_kind(const std::string& text, const std::string& source) {
  if (text == "antipodal") return SamplerKind::kAntipodal;
  if (text == "uniform") return SamplerKind::kUniform;
  throw Error(source + ": expected antipodal or uniform, got '" + text + "'");
}

}  // namespace graspscope::sessions
