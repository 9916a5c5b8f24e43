// docs/cli.md against the executable: each subcommand's section names every option that
// `graspscope SUB --help` lists, and no option that it lacks. The options are read from CLI11's
// help text, so that options added, renamed or shared between subcommands are checked as they are.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::run_graspscope;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The names listed under "Subcommands:" in `graspscope [PARENT] --help`, one a line before its
// description.
std::vector<std::string> subcommands(const std::string& parent = "") {
  const auto help = run_graspscope(parent + " --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  std::vector<std::string> names;
  bool in_list = false;
  for (const std::string& line : lines_of(help.out)) {
    if (line == "Subcommands:") {
      in_list = true;
    } else if (in_list && line.size() > 2 && line.rfind("  ", 0) == 0 && line[2] != ' ') {
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
    } else if (in_list && !line.empty() && line[0] != ' ') {
      in_list = false;  // the next heading
    }
  }
  return names;
}

// Every subcommand, and each subcommand's own subcommands as "SUB NESTED" (labels export).
std::vector<std::string> commands() {
  std::vector<std::string> all;
  for (const std::string& sub : subcommands()) {
    all.push_back(sub);
    for (const std::string& nested : subcommands(sub)) all.push_back(sub + " " + nested);
  }
  return all;
}

// The options of `graspscope SUB --help`. CLI11 starts an option's line with two spaces and its
// names, comma-separated ("-h,--help", "--soft-fingers,--no-soft-fingers{false}"), then its type
// and description; wrapped lines start further in. An option goes by its long names, or by its
// short one when it has none.
std::set<std::string> help_options(const std::string& sub) {
  const auto help = run_graspscope(sub + " --help");
  EXPECT_EQ(help.exit_code, 0) << sub << ": " << help.err;
  std::set<std::string> options;
  bool after_usage = false;  // the description above may hold anything
  for (const std::string& line : lines_of(help.out)) {
    after_usage = after_usage || line.rfind("Usage:", 0) == 0;
    if (!after_usage || line.rfind("  -", 0) != 0) continue;
    std::string names = line.substr(2, line.find(' ', 2) - 2);
    names = names.substr(0, names.find('{'));
    std::vector<std::string> long_names, short_names;
    std::istringstream list(names);
    for (std::string name; std::getline(list, name, ',');)
      (name.rfind("--", 0) == 0 ? long_names : short_names).push_back(name);
    for (const std::string& name : long_names.empty() ? short_names : long_names)
      options.insert(name);
  }
  return options;
}

// docs/cli.md's "## SUB" section, up to the next "## " heading; empty when there is none.
std::string doc_section(const std::string& sub) {
  static const std::string doc = testing::read_text(testing::source_dir() / "docs/cli.md");
  const std::string heading = "\n## " + sub + "\n";
  const std::size_t start = doc.find(heading);
  if (start == std::string::npos) return {};
  const std::size_t end = doc.find("\n## ", start + heading.size() - 1);
  return doc.substr(start + 1, end == std::string::npos ? std::string::npos : end - start - 1);
}

// Every --option the section mentions: in its synopsis, its tables and its prose alike.
std::set<std::string> doc_options(const std::string& section) {
  static const std::regex option(R"((?:^|[^\w-])(--\w[\w-]*))");
  std::set<std::string> options;
  for (std::sregex_iterator it(section.begin(), section.end(), option), end; it != end; ++it)
    options.insert((*it)[1].str());
  return options;
}

// Options that --help itself adds, not the subcommand's own.
bool is_help(const std::string& name) { return name == "--help" || name == "-h"; }

TEST(CliDoc, HelpIsReadAsCli11WritesIt) {
  const auto subs = commands();
  EXPECT_GE(subs.size(), 11u);
  for (const std::string& sub : subs)
    EXPECT_TRUE(help_options(sub).contains("--help")) << sub << ": --help not found in its help";
  EXPECT_EQ(doc_options("`--a`, `--b-c` and --d/--e; not -- or ---|: x--y"),
            (std::set<std::string>{"--a", "--b-c", "--d", "--e"}));
}

TEST(CliDoc, EverySubcommandHasASection) {
  for (const std::string& sub : commands())
    EXPECT_FALSE(doc_section(sub).empty()) << "docs/cli.md has no section \"## " << sub << "\"";
}

TEST(CliDoc, SectionsNameEveryOptionOfHelp) {
  for (const std::string& sub : commands()) {
    const std::set<std::string> documented = doc_options(doc_section(sub));
    for (const std::string& name : help_options(sub)) {
      if (is_help(name)) continue;
      EXPECT_TRUE(documented.contains(name)) << "`graspscope " << sub << " --help` lists " << name
                                             << ", docs/cli.md's section on " << sub << " does not";
    }
  }
}

TEST(CliDoc, SectionsNameNoOptionHelpLacks) {
  for (const std::string& sub : commands()) {
    const std::set<std::string> options = help_options(sub);
    for (const std::string& name : doc_options(doc_section(sub)))
      EXPECT_TRUE(options.contains(name)) << "docs/cli.md's section on " << sub << " names " << name
                                          << ", `graspscope " << sub << " --help` does not list it";
  }
}

}  // namespace
}  // namespace graspscope
