#include "schema_options.hpp"

#include <cctype>
#include <cstdlib>

#include "graspscope/core/error.hpp"

namespace graspscope::app {
namespace {

std::string sentence(std::string help) {
  if (!help.empty()) help[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(help[0])));
  return help;
}

// A number's range in the rule's words; CLI11 keeps the message and names the option.
CLI::Validator rule_check(const sessions::NumberRule& rule, bool integer) {
  return CLI::Validator(
      [rule, integer](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !rule.admits(value))
          return "expected " + rule.expected(integer) + ", got " + text;
        return "";
      },
      "", "");
}

}  // namespace

class SchemaOptions::Declaring : public sessions::OptionVisitor {
 public:
  explicit Declaring(SchemaOptions& options) : o_(options) {}

  void section(const char*, const char*, const std::function<void()>& body) override { body(); }
  void number(const char* key, double& value, const sessions::NumberRule& rule) override {
    Slot& s = slot(key);
    s.number = value;
    s.option = o_.command_.add_option(flag(key), s.number, help(rule, false))
                   ->capture_default_str()
                   ->check(rule_check(rule, false));
  }
  void integer(const char* key, int& value, const sessions::NumberRule& rule) override {
    Slot& s = slot(key);
    s.integer = value;
    s.option = o_.command_.add_option(flag(key), s.integer, help(rule, true))
                   ->capture_default_str()
                   ->check(rule_check(rule, true));
  }
  void seed(const char* key, std::uint64_t&, const char*) override {
    GS_CHECK(false, std::string("seeds are the shared --seed option, not ") + key);
  }
  void flag(const char* key, bool& value, const char* text) override {
    Slot& s = slot(key);
    s.flag = value;
    const std::string name = flag(key);
    s.option = o_.command_.add_flag(
        name + ",!--no-" + name.substr(2), s.flag,
        o_.prefix_ + sentence(text) + (value ? " (default on)" : " (default off)"));
  }
  void text(const char* key, std::string& value, const char* text) override {
    Slot& s = slot(key);
    s.text = value;
    s.option = o_.command_.add_option(flag(key), s.text, o_.prefix_ + sentence(text))
                   ->capture_default_str();
  }
  void choice(const char* key, std::string& value, const std::vector<std::string>& allowed,
              const char* text) override {
    Slot& s = slot(key);
    s.text = value;
    s.option = o_.command_.add_option(flag(key), s.text, o_.prefix_ + sentence(text))
                   ->capture_default_str()
                   ->check(CLI::IsMember(allowed));
  }
  void choices(const char* key, std::vector<std::string>& values,
               const std::vector<std::string>& allowed, const char* text) override {
    Slot& s = slot(key);
    s.texts = values;
    s.option = o_.command_.add_option(flag(key), s.texts, o_.prefix_ + sentence(text))
                   ->delimiter(',')
                   ->capture_default_str()
                   ->check(CLI::IsMember(allowed));
  }
  void path(const char* key, std::filesystem::path& value, bool, const char* text) override {
    Slot& s = slot(key);
    s.text = value.string();
    s.option = o_.command_.add_option(flag(key), s.text, o_.prefix_ + sentence(text));
  }
  void numbers(const char* key, std::vector<double>& values, std::size_t count, bool ascending,
               const sessions::NumberRule& rule) override {
    Slot& s = slot(key);
    s.numbers = values;
    std::string words = help(rule, false);
    if (count > 0) words += ", " + std::to_string(count) + " of them";
    if (ascending) words += ", ascending";
    s.option = o_.command_.add_option(flag(key), s.numbers, words + "; comma-separated")
                   ->delimiter(',')
                   ->capture_default_str()
                   ->check(rule_check(rule, false));
    if (count > 0) s.option->expected(static_cast<int>(count));
  }
  void objects(const char* key, std::vector<sessions::ObjectSpec>&, const char*,
               const std::function<void(sessions::ObjectSpec&)>&) override {
    GS_CHECK(false, std::string("no command-line form of the list ") + key);
  }

 private:
  Slot& slot(const char* key) {
    const auto [at, added] = o_.slots_.try_emplace(key);
    GS_CHECK(added, std::string("one option per key: ") + key);
    return at->second;
  }
  std::string flag(const char* key) const {
    if (const auto r = o_.renames_.find(key); r != o_.renames_.end()) return r->second;
    std::string name = std::string("--") + key;
    for (char& c : name)
      if (c == '_') c = '-';
    return name;
  }
  std::string help(const sessions::NumberRule& rule, bool integer) const {
    return o_.prefix_ + sentence(rule.help) + ": " + rule.expected(integer);
  }

  SchemaOptions& o_;
};

class SchemaOptions::Applying : public sessions::OptionVisitor {
 public:
  explicit Applying(const SchemaOptions& options) : o_(options) {}

  void section(const char*, const char*, const std::function<void()>& body) override { body(); }
  void number(const char* key, double& value, const sessions::NumberRule&) override {
    if (const Slot* s = given(key)) value = s->number;
  }
  void integer(const char* key, int& value, const sessions::NumberRule&) override {
    if (const Slot* s = given(key)) value = s->integer;
  }
  void seed(const char*, std::uint64_t&, const char*) override {}
  void flag(const char* key, bool& value, const char*) override {
    if (const Slot* s = given(key)) value = s->flag;
  }
  void text(const char* key, std::string& value, const char*) override {
    if (const Slot* s = given(key)) value = s->text;
  }
  void choice(const char* key, std::string& value, const std::vector<std::string>&,
              const char*) override {
    if (const Slot* s = given(key)) value = s->text;
  }
  void choices(const char* key, std::vector<std::string>& values, const std::vector<std::string>&,
               const char*) override {
    if (const Slot* s = given(key)) values = s->texts;
  }
  void path(const char* key, std::filesystem::path& value, bool, const char*) override {
    if (const Slot* s = given(key)) value = s->text;
  }
  void numbers(const char* key, std::vector<double>& values, std::size_t, bool ascending,
               const sessions::NumberRule&) override {
    const Slot* s = given(key);
    if (!s) return;
    for (std::size_t i = 1; ascending && i < s->numbers.size(); ++i)
      if (!(s->numbers[i - 1] < s->numbers[i]))
        throw Error(s->option->get_name() + ": expected ascending values");
    values = s->numbers;
  }
  void objects(const char*, std::vector<sessions::ObjectSpec>&, const char*,
               const std::function<void(sessions::ObjectSpec&)>&) override {}

 private:
  const Slot* given(const char* key) const {
    const auto s = o_.slots_.find(key);
    GS_CHECK(s != o_.slots_.end(), std::string("declared before it is applied: ") + key);
    return s->second.option->count() > 0 ? &s->second : nullptr;
  }

  const SchemaOptions& o_;
};

SchemaOptions::SchemaOptions(CLI::App& command, std::map<std::string, std::string> renames,
                             std::string prefix)
    : command_(command), renames_(std::move(renames)), prefix_(std::move(prefix)) {}

void SchemaOptions::declare(const Walk& walk) {
  Declaring visitor(*this);
  walk(visitor);
}

void SchemaOptions::apply(const Walk& walk) const {
  Applying visitor(*this);
  walk(visitor);
}

CLI::Option* SchemaOptions::option(const std::string& key) const {
  const auto s = slots_.find(key);
  GS_CHECK(s != slots_.end(), "an option of a declared key: " + key);
  return s->second.option;
}

}  // namespace graspscope::app
