#include "api_request.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "api_error.hpp"

namespace graspscope::serve {

std::string text_param(const httplib::Request& request, const std::string& name,
                       const std::string& fallback, std::size_t max_length) {
  if (!request.has_param(name)) return fallback;
  std::string value = request.get_param_value(name);
  if (value.size() > max_length)
    throw ApiError(
        400, "parameter '" + name + "': longer than " + std::to_string(max_length) + " characters");
  return value;
}

long long integer_param(const httplib::Request& request, const std::string& name,
                        long long fallback, long long lo, long long hi) {
  if (!request.has_param(name)) return fallback;
  const std::string text = request.get_param_value(name);
  long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi)
    throw ApiError(400, "parameter '" + name + "': expected an integer in " + std::to_string(lo) +
                            " .. " + std::to_string(hi) + ", found '" + text.substr(0, 40) + "'");
  return v;
}

double number_param(const httplib::Request& request, const std::string& name, double fallback,
                    double lo, double hi) {
  if (!request.has_param(name)) return fallback;
  const std::string text = request.get_param_value(name);
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v < lo ||
      v > hi)
    throw ApiError(400, "parameter '" + name + "': expected a number in [" + std::to_string(lo) +
                            ", " + std::to_string(hi) + "], found '" + text.substr(0, 40) + "'");
  return v;
}

PageRange page_range(const httplib::Request& request, std::size_t total, long long per_page) {
  PageRange r;
  r.page = integer_param(request, "page", 0, 0, 1ll << 40);
  r.per_page = integer_param(request, "per_page", per_page, 1, 500);
  r.first = std::min(total, static_cast<std::size_t>(r.page * r.per_page));
  r.last = std::min(total, r.first + static_cast<std::size_t>(r.per_page));
  return r;
}

}  // namespace graspscope::serve
