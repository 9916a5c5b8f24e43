#include "test_support.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "graspscope/core/error.hpp"

namespace graspscope::testing {
namespace fs = std::filesystem;

ScratchDir::ScratchDir() {
  std::random_device device;
  path_ = fs::temp_directory_path() /
          ("graspscope_test_" + std::to_string(::getpid()) + "_" + std::to_string(device()));
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

CommandResult run_command(const std::string& command_line) {
  const ScratchDir capture;
  const fs::path out = capture / "stdout", err = capture / "stderr";
  const std::string full = "(" + command_line + ") >" + shell_quote(out.string()) + " 2>" +
                           shell_quote(err.string()) + " </dev/null";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(full.c_str());
  CommandResult result;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_text(out);
  result.err = read_text(err);
  return result;
}

CommandResult run_graspscope(const std::string& arguments) {
  return run_command(shell_quote(GRASPSCOPE_BINARY) + " " + arguments);
}

CommandResult render_back(const fs::path& figure, const fs::path& png, double dpi) {
  const std::string r = std::to_string(dpi);
  if (figure.extension() == ".svg") {
    if (run_command("command -v rsvg-convert").exit_code != 0) return {127, "", "no rsvg-convert"};
    return run_command("rsvg-convert -d " + r + " -p " + r + " -f png -o " + quoted(png) + " " +
                       quoted(figure));
  }
  if (run_command("command -v pdftoppm").exit_code != 0) return {127, "", "no pdftoppm"};
  // pdftoppm names its output STEM.png.
  fs::path stem = png;
  stem.replace_extension();
  return run_command("pdftoppm -png -r " + r + " -singlefile " + quoted(figure) + " " +
                     quoted(stem));
}

CommandResult run_python(const std::string& program, const std::string& arguments) {
  return run_command("/usr/bin/python3 -c " + shell_quote(program) + " " + arguments);
}

std::string quoted(const fs::path& path) { return shell_quote(path.string()); }

fs::path source_dir() { return GRASPSCOPE_SOURCE_DIR; }

void expect_file_error(const std::function<void()>& action, const fs::path& path,
                       const std::string& reason) {
  try {
    action();
    ADD_FAILURE() << path << ": no error (expected '" << reason << "')";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path.string() + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what << " (expected '" << reason << "')";
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
}

}  // namespace graspscope::testing
