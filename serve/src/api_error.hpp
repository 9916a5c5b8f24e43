// What a handler of the viewer's API throws for a request it cannot answer: the HTTP status
// (4xx) and the message the JSON error carries.
#pragma once

#include <stdexcept>
#include <string>

namespace graspscope::serve {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

}  // namespace graspscope::serve
