// Command-line options made from the option rules of the session schema
// (sessions/option_visitor.hpp), so that a flag and the session key it stands for share one
// default, unit, range and help text: `--friction 50` is refused as `friction: 50` is.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "graspscope/sessions/option_visitor.hpp"

namespace graspscope::app {

class SchemaOptions {
 public:
  using Walk = std::function<void(sessions::OptionVisitor&)>;
  // A key's flag is --key with '-' for '_', unless renamed ({"samples", "--robust"}); prefix
  // starts each help text ("Analytic: ").
  explicit SchemaOptions(CLI::App& command, std::map<std::string, std::string> renames = {},
                         std::string prefix = "");

  // Before parsing: one option per key that walk visits, its default the field's value now.
  void declare(const Walk& walk);
  // After parsing: the same walk writes every option given into its field (and the walk's own
  // conversions, such as a choice's enum, run on the given values).
  void apply(const Walk& walk) const;
  // The option of a key, to tie it to others (excludes, needs).
  CLI::Option* option(const std::string& key) const;

  // What a declared option holds until apply writes it into its field.
  struct Slot {
    CLI::Option* option = nullptr;
    double number = 0;
    int integer = 0;
    bool flag = false;
    std::string text;
    std::vector<double> numbers;
    std::vector<std::string> texts;
  };

 private:
  class Declaring;  // the visitors of declare and apply
  class Applying;
  CLI::App& command_;
  std::map<std::string, std::string> renames_;
  std::string prefix_;
  std::map<std::string, Slot> slots_;  // by key; nodes stay put, so CLI11 may bind to them
};

}  // namespace graspscope::app
