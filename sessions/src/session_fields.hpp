// Every key of a session file, described once: visit_session walks a SessionSpec's fields with
// their units, ranges and help (option_visitor.hpp), and the reader, the commented defaults, the
// resolved YAML and the JSON are visitors of that one walk.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "graspscope/sessions/option_visitor.hpp"
#include "graspscope/sessions/session_spec.hpp"

namespace graspscope::sessions {

void visit_session(SessionSpec& spec, OptionVisitor& visitor);

// The checks between keys (a scorer's required file, depth offsets in order) once all are read;
// Error "FILE: key.path: ...".
void check_session(const SessionSpec& spec);

}  // namespace graspscope::sessions
