// Who may talk to the viewer: a request must name the server as its Host (a page of another
// site that resolves its own name to 127.0.0.1 cannot reach the API: DNS rebinding) and, when
// the server has a token, carry it: as ?token= (the printed URL; the answer sets a cookie so the
// page's later requests carry it), the cookie, or an X-Graspscope-Token header.
#pragma once

#include <string>

#include "http_library.hpp"

namespace graspscope::serve {

class AccessGuard {
 public:
  AccessGuard(std::string token, std::string host)
      : token_(std::move(token)), host_(std::move(host)) {}
  void set_port(int port) { port_ = port; }
  // False after answering the request itself (403 or 401 with a JSON error).
  bool admit(const httplib::Request& request, httplib::Response& response) const;

 private:
  bool host_allowed(const std::string& host_header) const;
  std::string token_;
  std::string host_;
  int port_ = 0;
};

}  // namespace graspscope::serve
