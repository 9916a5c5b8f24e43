// The toolkit's error policy: graspscope::Error for bad input (a user message naming the file, key
// or value), RunError for a run that failed on good input, GS_CHECK for broken invariants (a bug,
// reported with file:line).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "graspscope/core/export.hpp"

namespace graspscope {

// what as one printable line: its lines joined with "; " (each trimmed, empty ones dropped), and
// every other control character (an ANSI escape from a file's key, a NUL) written as \xNN, so
// that no message can move a terminal's cursor or split into lines.
GRASPSCOPE_CORE_API std::string printable_line(std::string_view what);

// Bad input: a file, a key or a value. The CLI prints what() and exits 2; what() is always one
// printable line (printable_line), whatever a file held.
class GRASPSCOPE_CORE_API Error : public std::runtime_error {
 public:
  explicit Error(std::string_view what);
  ~Error() override;
};

// "PATH: what" - the form every file-related message takes.
[[noreturn]] GRASPSCOPE_CORE_API void throw_file_error(const std::filesystem::path& path,
                                                       std::string_view what);

// The run failed although its input was good: no off-screen OpenGL context, a renderer module that
// does not load, a disk that fills up. The CLI prints what() and exits 1. Not an Error, so that
// code which lets bad input through (catch (const Error&)) never mistakes one for the other.
class GRASPSCOPE_CORE_API RunError : public std::runtime_error {
 public:
  // what() is printable_line(what): the CLI's report is one line, whatever a library or the
  // system said.
  explicit RunError(std::string_view what);
  // Defined in error.cpp, so that the type's identity lives in the core library alone and a
  // RunError thrown in a dlopen()ed module is caught as one.
  ~RunError() override;
};

// "PATH: what" for a file the run could not write or read back (disk full, I/O error).
[[noreturn]] GRASPSCOPE_CORE_API void throw_file_run_error(const std::filesystem::path& path,
                                                           std::string_view what);

// A broken invariant inside the toolkit: not a user message.
class GRASPSCOPE_CORE_API InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] GRASPSCOPE_CORE_API void fail_invariant(const char* file, int line,
                                                     const char* condition,
                                                     std::string_view detail);

}  // namespace graspscope

#define GS_CHECK(condition, detail)                                           \
  do {                                                                        \
    if (!(condition)) {                                                       \
      ::graspscope::fail_invariant(__FILE__, __LINE__, #condition, (detail)); \
    }                                                                         \
  } while (false)
