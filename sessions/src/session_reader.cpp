// Reading a session file: the visitor of session_fields that takes each key from the YAML, checks
// its type and range, and rejects keys it does not know with the nearest known one.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <optional>
#include <set>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/spelling.hpp"
#include "session_fields.hpp"

namespace graspscope::sessions {
namespace fs = std::filesystem;
namespace {

std::string join(const std::vector<std::string>& words) {
  std::string list;
  for (const auto& w : words) list.append(list.empty() ? "" : ", ").append(w);
  return list;
}

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return std::string(1, '\'').append(node.Scalar()).append(1, '\'');
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  return "nothing";
}

class YamlSessionReader final : public OptionVisitor {
 public:
  YamlSessionReader(fs::path file, const YAML::Node& root) : file_(std::move(file)) {
    levels_.push_back({root, "", {}});
  }

  void finish() { reject_unknown(levels_.back()); }

  void section(const char* key, const char*, const std::function<void()>& body) override {
    const auto node = child(key);
    if (node && !node->IsMap())
      fail(*node, path(key), "expected a mapping, found " + describe(*node));
    levels_.push_back({node.value_or(YAML::Node()), path(key), {}});
    body();
    reject_unknown(levels_.back());
    levels_.pop_back();
  }

  void number(const char* key, double& value, const NumberRule& rule) override {
    if (const auto node = child(key)) value = read_number(*node, path(key), rule, false);
  }

  void integer(const char* key, int& value, const NumberRule& rule) override {
    if (const auto node = child(key))
      value = static_cast<int>(read_number(*node, path(key), rule, true));
  }

  void seed(const char* key, std::uint64_t& value, const char*) override {
    const auto node = child(key);
    if (!node) return;
    try {
      value = node->as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(*node, path(key), "expected a non-negative integer, found " + describe(*node));
    }
  }

  void flag(const char* key, bool& value, const char*) override {
    const auto node = child(key);
    if (!node) return;
    try {
      value = node->as<bool>();
    } catch (const YAML::Exception&) {
      fail(*node, path(key), "expected true or false, found " + describe(*node));
    }
  }

  void text(const char* key, std::string& value, const char*) override {
    if (const auto node = child(key)) value = scalar(*node, path(key), "a string");
  }

  void choice(const char* key, std::string& value, const std::vector<std::string>& allowed,
              const char*) override {
    if (const auto node = child(key)) value = read_choice(*node, path(key), allowed);
  }

  void choices(const char* key, std::vector<std::string>& values,
               const std::vector<std::string>& allowed, const char*) override {
    const auto node = child(key);
    if (!node) return;
    if (!node->IsSequence() || node->size() == 0)
      fail(*node, path(key), "expected a list of at least one of " + join(allowed));
    values.clear();
    for (std::size_t i = 0; i < node->size(); ++i)
      values.push_back(read_choice((*node)[i], indexed(key, i), allowed));
  }

  void path(const char* key, fs::path& value, bool required, const char*) override {
    const auto node = child(key);
    if (!node) {
      if (required) fail(levels_.back().node, path(key), "missing (a file path)");
      return;
    }
    const std::string text = scalar(*node, path(key), "a file path");
    if (text.empty()) {
      if (required) fail(*node, path(key), "expected a file path, found ''");
      value.clear();
      return;
    }
    value = (file_.parent_path() / text).lexically_normal();
  }

  void numbers(const char* key, std::vector<double>& values, std::size_t count, bool ascending,
               const NumberRule& rule) override {
    const auto node = child(key);
    if (!node) return;
    const std::string at = path(key);
    if (!node->IsSequence() || (count > 0 && node->size() != count)) {
      std::string want =
          count > 0 ? "a list of " + std::to_string(count) : std::string("a list of");
      want.append(" numbers (").append(rule.expected(false)).append(")");
      fail(*node, at, "expected " + want + ", found " + describe(*node));
    }
    values.clear();
    for (std::size_t i = 0; i < node->size(); ++i) {
      values.push_back(read_number((*node)[i], indexed(key, i), rule, false));
      if (ascending && i > 0 && values[i] <= values[i - 1])
        fail((*node)[i], at, "values must ascend");
    }
  }

  void objects(const char* key, std::vector<ObjectSpec>& objects, const char*,
               const std::function<void(ObjectSpec&)>& body) override {
    const auto node = child(key);
    const std::string at = path(key);
    if (!node || !node->IsSequence() || node->size() == 0)
      fail(node.value_or(levels_.back().node), at, "expected a list of at least one object");
    objects.clear();
    for (std::size_t i = 0; i < node->size(); ++i) {
      const YAML::Node item = (*node)[i];
      const std::string item_path = indexed(key, i);
      if (!item.IsMap()) fail(item, item_path, "expected a mapping, found " + describe(item));
      ObjectSpec object;
      object.origin = where(item) + ": " + item_path;
      levels_.push_back({item, item_path, {}});
      body(object);
      reject_unknown(levels_.back());
      levels_.pop_back();
      objects.push_back(std::move(object));
    }
  }

 private:
  struct Level {
    YAML::Node node;  // a mapping, or null when the section is absent
    std::string path;
    std::vector<std::string> known;  // keys visited so far
  };

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    throw Error(where(node) + ": " + key + ": " + what);
  }

  std::string where(const YAML::Node& node) const {
    std::string at = file_.string();
    if (node.Mark().line >= 0) at.append(1, ':').append(std::to_string(node.Mark().line + 1));
    return at;
  }

  std::string path(const char* key) const {
    const std::string& parent = levels_.back().path;
    return parent.empty() ? std::string(key) : std::string(parent).append(1, '.').append(key);
  }

  std::string indexed(const char* key, std::size_t i) const {
    return path(key).append(1, '[').append(std::to_string(i)).append(1, ']');
  }

  std::optional<YAML::Node> child(const char* key) {
    Level& level = levels_.back();
    level.known.emplace_back(key);
    if (!level.node.IsMap()) return std::nullopt;
    const YAML::Node& map = level.node;
    const YAML::Node value = map[key];
    if (!value.IsDefined()) return std::nullopt;
    return value;
  }

  void reject_unknown(const Level& level) const {
    if (!level.node.IsMap()) return;
    std::set<std::string> seen;
    for (const auto& entry : level.node) {
      const std::string at = level.path.empty() ? std::string("") : level.path + ".";
      if (!entry.first.IsScalar()) fail(entry.first, level.path, "keys must be plain names");
      const std::string name = entry.first.Scalar();
      if (!seen.insert(name).second) fail(entry.first, at + name, "given twice");
      if (std::find(level.known.begin(), level.known.end(), name) != level.known.end()) continue;
      std::string hint = did_you_mean(name, level.known);
      if (hint.empty()) hint = " (expected one of: " + join(level.known) + ")";
      fail(entry.first, at + name, "unknown key" + hint);
    }
  }

  std::string scalar(const YAML::Node& node, const std::string& at, const char* expected) const {
    if (!node.IsScalar())
      fail(node, at, std::string("expected ").append(expected).append(", found ") + describe(node));
    return node.Scalar();
  }

  double read_number(const YAML::Node& node, const std::string& at, const NumberRule& rule,
                     bool integer) const {
    double value = 0.0;
    bool parsed = node.IsScalar();
    if (parsed) {
      try {
        value = integer ? static_cast<double>(node.as<long long>()) : node.as<double>();
      } catch (const YAML::Exception&) {
        parsed = false;
      }
    }
    if (!parsed) fail(node, at, "expected " + rule.expected(integer) + ", found " + describe(node));
    if (!rule.admits(value))
      fail(node, at, describe(node) + " is out of range: expected " + rule.expected(integer));
    return value;
  }

  std::string read_choice(const YAML::Node& node, const std::string& at,
                          const std::vector<std::string>& allowed) const {
    const std::string value = scalar(node, at, "a name");
    if (std::find(allowed.begin(), allowed.end(), value) == allowed.end())
      fail(node, at,
           "'" + value + "' is not one of " + join(allowed) + did_you_mean(value, allowed));
    return value;
  }

  fs::path file_;
  std::vector<Level> levels_;
};

}  // namespace

SessionSpec read_session_file(const fs::path& path) {
  const std::string text = read_file(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(path.string() + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  return read_session_node(root, path);
}

SessionSpec read_session_node(const YAML::Node& root, const fs::path& file) {
  if (!root.IsMap() || !root["scene"])
    throw Error(file.string() + ": scene: missing: the file needs a 'scene:' section");
  SessionSpec spec;
  spec.file = file;
  YamlSessionReader reader(file, root);
  visit_session(spec, reader);
  reader.finish();
  check_session(spec);
  return spec;
}

}  // namespace graspscope::sessions
