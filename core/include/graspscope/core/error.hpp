// The toolkit's error policy: graspscope::Error for bad input (a user message naming the file, key
// or value), GS_CHECK for broken invariants (a bug, reported with file:line).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace graspscope {

// Bad input: a file, a key or a value. The CLI prints what() on one line and exits 2.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "PATH: what" - the form every file-related message takes.
[[noreturn]] void throw_file_error(const std::filesystem::path& path, std::string_view what);

// A broken invariant inside the toolkit: not a user message.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void fail_invariant(const char* file, int line, const char* condition,
                                 std::string_view detail);

}  // namespace graspscope

#define GS_CHECK(condition, detail)                                           \
  do {                                                                        \
    if (!(condition)) {                                                       \
      ::graspscope::fail_invariant(__FILE__, __LINE__, #condition, (detail)); \
    }                                                                         \
  } while (false)
