#include "access_guard.hpp"

#include "graspscope/serve/viewer_server.hpp"
#include "viewer_api.hpp"

namespace graspscope::serve {
namespace {

constexpr char kCookie[] = "graspscope_token";

// Compares without stopping at the first difference, so the time taken tells nothing.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string cookie_value(const std::string& cookies, const std::string& name) {
  std::size_t at = 0;
  while (at < cookies.size()) {
    const std::size_t end = std::min(cookies.find(';', at), cookies.size());
    std::string pair = cookies.substr(at, end - at);
    pair.erase(0, pair.find_first_not_of(' '));
    if (pair.starts_with(name) && pair.size() > name.size() && pair[name.size()] == '=')
      return pair.substr(name.size() + 1);
    at = end + 1;
  }
  return {};
}

}  // namespace

bool AccessGuard::host_allowed(const std::string& header) const {
  if (!is_loopback_host(host_)) return true;  // reached by its address: the token guards it
  const std::string port = std::to_string(port_);
  const std::size_t colon = header.rfind(':');
  const bool bracketed = !header.empty() && header.back() == ']';  // [::1] without a port
  const std::string name =
      colon == std::string::npos || bracketed ? header : header.substr(0, colon);
  if (colon != std::string::npos && !bracketed && header.substr(colon + 1) != port) return false;
  return name == "127.0.0.1" || name == "localhost" || name == "[::1]" || name == host_;
}

bool AccessGuard::admit(const httplib::Request& request, httplib::Response& response) const {
  if (!host_allowed(request.get_header_value("Host"))) {
    answer_error(
        response, 403,
        "Host '" + request.get_header_value("Host").substr(0, 100) + "' is not this server's");
    return false;
  }
  if (token_.empty()) return true;
  if (request.has_param("token")) {
    if (!same_secret(request.get_param_value("token"), token_)) {
      answer_error(response, 403, "wrong access token");
      return false;
    }
    response.set_header(
        "Set-Cookie", std::string(kCookie) + "=" + token_ + "; Path=/; HttpOnly; SameSite=Strict");
    return true;
  }
  const std::string header = request.get_header_value("X-Graspscope-Token");
  const std::string cookie = cookie_value(request.get_header_value("Cookie"), kCookie);
  if (header.empty() && cookie.empty()) {
    answer_error(response, 401,
                 "an access token is needed: open the URL that `graspscope serve` printed");
    return false;
  }
  if (!same_secret(header.empty() ? cookie : header, token_)) {
    answer_error(response, 403, "wrong access token");
    return false;
  }
  return true;
}

}  // namespace graspscope::serve
