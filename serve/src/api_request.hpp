// The query parameters of the viewer's API, each checked as the session file's numbers are:
// a missing one takes its default, a bad or out-of-range one is a 400 naming it.
#pragma once

#include <string>

#include "http_library.hpp"

namespace graspscope::serve {

std::string text_param(const httplib::Request& request, const std::string& name,
                       const std::string& fallback, std::size_t max_length = 512);
long long integer_param(const httplib::Request& request, const std::string& name,
                        long long fallback, long long lo, long long hi);
double number_param(const httplib::Request& request, const std::string& name, double fallback,
                    double lo, double hi);

// ?page=N&per_page=K (at most 500) over a list of total items: the items [first, last) to answer.
struct PageRange {
  long long page = 0, per_page = 0;
  std::size_t first = 0, last = 0;
};
PageRange page_range(const httplib::Request& request, std::size_t total, long long per_page);

}  // namespace graspscope::serve
