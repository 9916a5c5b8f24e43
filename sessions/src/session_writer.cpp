// Writing sessions: the commented defaults file, the resolved session as YAML (paths absolute)
// and as JSON, all visitors of session_fields.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "session_fields.hpp"

namespace graspscope::sessions {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kCommentColumn = 34;

// The shortest text that reads back as v.
std::string number_text(double v) {
  char buffer[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    const bool plain = std::string(buffer).find('e') == std::string::npos || std::abs(v) < 1e-4 ||
                       std::abs(v) >= 1e15;
    if (std::strtod(buffer, nullptr) == v && plain) break;
  }
  std::string text = buffer;
  // YAML would read "1e-05" as a string without a dot in its mantissa.
  const auto e = text.find('e');
  if (e != std::string::npos && text.substr(0, e).find('.') == std::string::npos)
    text.insert(e, ".0");
  return text;
}

std::string single_quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out.append(c == '\'' ? "''" : std::string(1, c));
  return out.append("'");
}

std::string absolute_path(const fs::path& p) {
  return p.empty() ? std::string() : fs::absolute(p).lexically_normal().string();
}

class YamlSessionWriter final : public OptionVisitor {
 public:
  YamlSessionWriter(bool comments, bool scene_only)
      : comments_(comments), scene_only_(scene_only) {}

  std::string text() const { return out_; }

  void section(const char* key, const char* help, const std::function<void()>& body) override {
    const bool top = depth_ == 0;
    if (top) writing_ = !scene_only_ || std::string(key) == "scene";
    line(std::string(key) + ":", help);
    ++depth_;
    body();
    --depth_;
    if (top) writing_ = !scene_only_;
  }

  void number(const char* key, double& value, const NumberRule& rule) override {
    entry(key, number_text(value), described(rule, false));
  }
  void integer(const char* key, int& value, const NumberRule& rule) override {
    entry(key, std::to_string(value), described(rule, true));
  }
  void seed(const char* key, std::uint64_t& value, const char* help) override {
    entry(key, std::to_string(value), help);
  }
  void flag(const char* key, bool& value, const char* help) override {
    entry(key, value ? "true" : "false", help);
  }
  void text(const char* key, std::string& value, const char* help) override {
    entry(key, single_quoted(value), help);
  }
  void choice(const char* key, std::string& value, const std::vector<std::string>& allowed,
              const char* help) override {
    entry(key, value, std::string(help).append(" (").append(list(allowed, " | ")).append(")"));
  }
  void choices(const char* key, std::vector<std::string>& values,
               const std::vector<std::string>& allowed, const char* help) override {
    entry(key, bracketed(values),
          std::string(help).append(": any of ").append(list(allowed, ", ")));
  }
  void path(const char* key, fs::path& value, bool, const char* help) override {
    entry(key, single_quoted(comments_ ? value.string() : absolute_path(value)), help);
  }
  void numbers(const char* key, std::vector<double>& values, std::size_t, bool,
               const NumberRule& rule) override {
    std::vector<std::string> texts;
    for (const double v : values) texts.push_back(number_text(v));
    entry(key, bracketed(texts), described(rule, false));
  }
  void objects(const char* key, std::vector<ObjectSpec>& objects, const char* help,
               const std::function<void(ObjectSpec&)>& body) override {
    line(std::string(key) + ":", help);
    for (ObjectSpec& object : objects) {
      item_start_ = true;
      depth_ += 2;
      body(object);
      depth_ -= 2;
    }
  }

 private:
  static std::string list(const std::vector<std::string>& words, const char* separator) {
    std::string out;
    for (const auto& w : words) out.append(out.empty() ? "" : separator).append(w);
    return out;
  }

  static std::string bracketed(const std::vector<std::string>& words) {
    return std::string("[").append(list(words, ", ")).append("]");
  }

  static std::string described(const NumberRule& rule, bool integer) {
    return std::string(rule.help).append("; ").append(rule.expected(integer));
  }

  void entry(const char* key, const std::string& value, const std::string& help) {
    line(std::string(key) + ": " + value, help);
  }

  void line(const std::string& content, const std::string& help) {
    if (!writing_) return;
    std::string text(2 * depth_, ' ');
    if (item_start_) {
      text[text.size() - 2] = '-';
      item_start_ = false;
    }
    text.append(content);
    if (comments_ && !help.empty()) {
      text.append(text.size() < kCommentColumn ? kCommentColumn - text.size() : 1, ' ');
      text.append("# ").append(help);
    }
    out_.append(text).append(1, '\n');
  }

  bool comments_;
  bool scene_only_;
  bool writing_ = !scene_only_;  // false outside the scene section of a scene-only file
  int depth_ = 0;
  bool item_start_ = false;
  std::string out_;
};

class JsonSessionWriter final : public OptionVisitor {
 public:
  nlohmann::json result() const { return stack_.front(); }

  void section(const char* key, const char*, const std::function<void()>& body) override {
    stack_.emplace_back(nlohmann::json::object());
    body();
    nlohmann::json done = std::move(stack_.back());
    stack_.pop_back();
    stack_.back()[key] = std::move(done);
  }
  void number(const char* key, double& value, const NumberRule&) override { set(key, value); }
  void integer(const char* key, int& value, const NumberRule&) override { set(key, value); }
  void seed(const char* key, std::uint64_t& value, const char*) override { set(key, value); }
  void flag(const char* key, bool& value, const char*) override { set(key, value); }
  void text(const char* key, std::string& value, const char*) override { set(key, value); }
  void choice(const char* key, std::string& value, const std::vector<std::string>&,
              const char*) override {
    set(key, value);
  }
  void choices(const char* key, std::vector<std::string>& values, const std::vector<std::string>&,
               const char*) override {
    set(key, values);
  }
  void path(const char* key, fs::path& value, bool, const char*) override {
    set(key, absolute_path(value));
  }
  void numbers(const char* key, std::vector<double>& values, std::size_t, bool,
               const NumberRule&) override {
    set(key, values);
  }
  void objects(const char* key, std::vector<ObjectSpec>& objects, const char*,
               const std::function<void(ObjectSpec&)>& body) override {
    nlohmann::json list = nlohmann::json::array();
    for (ObjectSpec& object : objects) {
      stack_.emplace_back(nlohmann::json::object());
      body(object);
      list.push_back(std::move(stack_.back()));
      stack_.pop_back();
    }
    set(key, std::move(list));
  }

 private:
  void set(const char* key, nlohmann::json value) { stack_.back()[key] = std::move(value); }
  std::vector<nlohmann::json> stack_ = {nlohmann::json::object()};
};

}  // namespace

std::string session_defaults_yaml() {
  SessionSpec spec;
  ObjectSpec example;
  example.mesh = "meshes/box.obj";
  spec.scene.objects = {example};
  YamlSessionWriter writer(true, false);
  visit_session(spec, writer);
  return "# A graspscope session: every key at its default. Lengths in metres, angles in degrees,\n"
         "# image positions in pixels; paths are relative to this file's folder. Run it with\n"
         "# `graspscope run SESSION.yaml --out DIR`.\n" +
         writer.text();
}

std::string session_yaml(const SessionSpec& spec, bool scene_only) {
  SessionSpec copy = spec;
  YamlSessionWriter writer(false, scene_only);
  visit_session(copy, writer);
  return writer.text();
}

nlohmann::json session_json(const SessionSpec& spec) {
  SessionSpec copy = spec;
  JsonSessionWriter writer;
  visit_session(copy, writer);
  return writer.result();
}

}  // namespace graspscope::sessions
