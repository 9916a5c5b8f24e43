// Shared test helpers: scratch folders, running the graspscope executable and Debian's Python
// (/usr/bin/python3 with numpy, scipy, scikit-learn) as independent references.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace graspscope::testing {

// A fresh folder under the system temp dir, removed when the object goes.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
  double seconds = 0.0;
};

// Runs a shell command line; stdout and stderr are captured separately.
CommandResult run_command(const std::string& command_line);
// Runs the graspscope executable with the given arguments (already shell-quoted where needed).
CommandResult run_graspscope(const std::string& arguments);
// Runs a Python program with Debian's interpreter; arguments follow the program.
CommandResult run_python(const std::string& program, const std::string& arguments = "");

// Renders a figure file back as a PNG at dpi, as a reader's viewer would: .svg with librsvg's
// rsvg-convert, .pdf with poppler's pdftoppm. Exit code 127 when the tool is not installed.
CommandResult render_back(const std::filesystem::path& figure, const std::filesystem::path& png,
                          double dpi);

// action must throw graspscope::Error with a one-line message "PATH: ..." containing reason.
void expect_file_error(const std::function<void()>& action, const std::filesystem::path& path,
                       const std::string& reason);

std::string shell_quote(const std::string& text);
// A path quoted for a shell command line.
std::string quoted(const std::filesystem::path& path);
void write_text(const std::filesystem::path& path, const std::string& text);
std::string read_text(const std::filesystem::path& path);
std::filesystem::path source_dir();

}  // namespace graspscope::testing
