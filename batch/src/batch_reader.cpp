// Reading a batch file: the session template, the matrix of objects, poses, scorers and seeds,
// and the lists of audits and confusions, expanded into items with their ids. Each item's
// session is composed from the file's own YAML nodes, so the session reader checks every key
// and names the line it came from.
#include <glob.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "graspscope/batch/batch_spec.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/shard.hpp"
#include "graspscope/core/spelling.hpp"
#include "graspscope/core/stable_id.hpp"
#include "graspscope/sessions/session_spec.hpp"

namespace graspscope::batch {
namespace fs = std::filesystem;
namespace {

const std::vector<std::string> kTopKeys = {"session", "objects", "scorers",
                                           "seeds",   "audits",  "confusions"};
// The options of `graspscope audit` and `graspscope confusion` an item may give, and whether
// each is a path (relative to the batch file) or a list (comma-joined on the command line).
struct ItemOption {
  std::string key;
  bool path = false, list = false, flag = false, required = false;
};
const std::vector<ItemOption> kAuditOptions = {{"dataset", true, false, false, true},
                                               {"metric"},
                                               {"method"},
                                               {"classes"},
                                               {"threshold"},
                                               {"bootstraps"},
                                               {"samples"},
                                               {"seed"},
                                               {"fields", false, true},
                                               {"strict", false, false, true},
                                               {"parts"}};
const std::vector<ItemOption> kConfusionOptions = {{"name"},
                                                   {"truth", true, false, false, true},
                                                   {"pred", true, false, false, true},
                                                   {"classes"},
                                                   {"ids", true},
                                                   {"dataset", true},
                                                   {"pred2", true},
                                                   {"names", false, true},
                                                   {"format"},
                                                   {"dpi"}};

struct Source {
  fs::path file;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    std::string at = file.string();
    if (node.Mark().line >= 0) at.append(1, ':').append(std::to_string(node.Mark().line + 1));
    throw Error(at + ": " + key + ": " + what);
  }
};

std::string join(const std::vector<std::string>& words) {
  std::string list;
  for (const auto& w : words) list.append(list.empty() ? "" : ", ").append(w);
  return list;
}

std::string indexed(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

void check_keys(const Source& source, const YAML::Node& map, const std::string& at,
                const std::vector<std::string>& known) {
  std::set<std::string> seen;
  for (const auto& entry : map) {
    const std::string name = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    const std::string key = at.empty() ? name : at + "." + name;
    if (!entry.first.IsScalar()) source.fail(entry.first, at, "keys must be plain names");
    if (!seen.insert(name).second) source.fail(entry.first, key, "given twice");
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string hint = did_you_mean(name, known);
    if (hint.empty()) hint = " (expected one of: " + join(known) + ")";
    source.fail(entry.first, key, "unknown key" + hint);
  }
}

YAML::Node mapping(const Source& source, const YAML::Node& node, const std::string& at) {
  if (!node.IsMap()) source.fail(node, at, "expected a mapping");
  return node;
}

std::string scalar(const Source& source, const YAML::Node& node, const std::string& at,
                   const char* expected) {
  if (!node.IsScalar() || node.Scalar().empty())
    source.fail(node, at, std::string("expected ") + expected);
  return node.Scalar();
}

// A new mapping holding map's entries (the same nodes, so their lines stay), without `drop`.
YAML::Node copy_without(const YAML::Node& map, const std::vector<std::string>& drop) {
  YAML::Node copy(YAML::NodeType::Map);
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    // The key node itself too, so that a message about the key names its line.
    if (std::find(drop.begin(), drop.end(), key) == drop.end())
      copy.force_insert(entry.first, entry.second);
  }
  return copy;
}

fs::path absolute_from(const fs::path& base_file, const std::string& text) {
  return (fs::absolute(base_file).parent_path() / text).lexically_normal();
}

// Every file a glob pattern names, sorted; a pattern without wildcards names itself.
std::vector<fs::path> expand_glob(const Source& source, const YAML::Node& node,
                                  const std::string& at, const fs::path& pattern) {
  glob_t found{};
  const int status = ::glob(pattern.c_str(), GLOB_ERR | GLOB_NOSORT, nullptr, &found);
  std::vector<fs::path> files;
  for (std::size_t i = 0; status == 0 && i < found.gl_pathc; ++i) {
    std::error_code ec;
    if (fs::is_regular_file(found.gl_pathv[i], ec)) files.emplace_back(found.gl_pathv[i]);
  }
  ::globfree(&found);
  std::sort(files.begin(), files.end());
  if (files.empty()) source.fail(node, at, "'" + pattern.string() + "' matches no file");
  return files;
}

// What a folder input (a dataset) holds: its files' names and sizes, so that a dataset changed
// in place makes new items.
std::string listing_id(const fs::path& folder) {
  std::vector<std::string> entries;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(folder, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    entries.push_back(it->path().lexically_relative(folder).string() + "\t" +
                      std::to_string(it->file_size(ec)));
  }
  std::sort(entries.begin(), entries.end());
  std::string text;
  for (const auto& e : entries) text.append(e).append(1, '\n');
  return stable_id(text);
}

YAML::Node load_yaml(const fs::path& path) {
  const std::string text = read_file(path);
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(path.string() + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
}

// The scene part of one item: a mapping for the session's `scene:` key, its label and pose.
struct SceneChoice {
  YAML::Node scene;
  std::string object;
  std::optional<int> pose;
  YAML::Node origin;  // the batch entry, for messages
  std::string origin_key;
};

// A scene file's `scene:` mapping with each object's mesh made absolute, since the item's
// session is read as if it were the batch file (or the template) and not the scene file.
YAML::Node rebased_scene(const fs::path& scene_file) {
  sessions::read_scene_file(scene_file);  // its own errors, naming its own lines
  const YAML::Node root = load_yaml(scene_file);
  YAML::Node scene = copy_without(root["scene"], {"objects"});
  YAML::Node objects(YAML::NodeType::Sequence);
  for (const auto& object : root["scene"]["objects"]) {
    YAML::Node copy = copy_without(object, {"mesh"});
    copy["mesh"] = absolute_from(scene_file, object["mesh"].Scalar()).string();
    objects.push_back(copy);
  }
  scene["objects"] = objects;
  return scene;
}

class BatchReader {
 public:
  explicit BatchReader(fs::path file) : source_{std::move(file)} {}

  BatchSpec read() {
    const YAML::Node root = load_yaml(source_.file);
    if (!root.IsMap())
      throw Error(source_.file.string() + ": expected a mapping of " + join(kTopKeys));
    check_keys(source_, root, "", kTopKeys);
    read_template(root["session"]);
    BatchSpec spec;
    spec.file = source_.file;
    if (root["objects"] || root["scorers"] || root["seeds"] ||
        (!root["audits"] && !root["confusions"]))
      add_sessions(root, spec);
    if (const YAML::Node audits = root["audits"])
      add_commands(audits, "audits", "audit", kAuditOptions, ItemKind::kAudit, spec);
    if (const YAML::Node confusions = root["confusions"])
      add_commands(confusions, "confusions", "confusion", kConfusionOptions, ItemKind::kConfusion,
                   spec);
    if (spec.items.empty()) throw Error(source_.file.string() + ": the batch has no items");
    return spec;
  }

 private:
  // `session:` absent, a mapping of session keys in the batch file, or a session file's path.
  void read_template(const YAML::Node& node) {
    template_file_ = source_.file;
    template_ = YAML::Node(YAML::NodeType::Map);
    if (!node) return;
    if (node.IsScalar()) {
      template_file_ = absolute_from(source_.file, node.Scalar());
      sessions::read_session_file(template_file_);  // its own errors, naming its own lines
      template_ = load_yaml(template_file_);
      template_from_file_ = true;
      return;
    }
    template_ = mapping(source_, node, "session");
  }

  void add_sessions(const YAML::Node& root, BatchSpec& spec) {
    const std::vector<SceneChoice> scenes = read_objects(root["objects"]);
    sample_scene_ = scenes.front().scene;
    const std::vector<YAML::Node> scorers = read_scorers(root["scorers"]);
    const std::vector<std::uint64_t> seeds = read_seeds(root["seeds"]);
    std::map<std::string, std::string> made_by;  // id -> the entries that made it
    for (const SceneChoice& scene : scenes) {
      for (std::size_t s = 0; s < scorers.size(); ++s) {
        for (const std::uint64_t seed : seeds) {
          YAML::Node session = copy_without(template_, {"scene", "scorer", "seed"});
          session["scene"] = scene.scene;
          if (scorers[s].IsMap())
            session["scorer"] = scorers[s];
          else if (std::as_const(template_)["scorer"])
            session["scorer"] = std::as_const(template_)["scorer"];
          session["seed"] = seed;
          const sessions::SessionSpec resolved =
              sessions::read_session_node(session, template_file_);
          BatchItem item;
          item.kind = ItemKind::kSession;
          item.object = scene.object;
          item.pose = scene.pose;
          item.scorer = resolved.scorer.display_name();
          item.seed = seed;
          item.session_yaml = sessions::session_yaml(resolved);
          item.id = stable_id(item.session_yaml + inputs_text(resolved));
          const std::string entry = scene.origin_key + ", scorers[" + std::to_string(s) +
                                    "], seed " + std::to_string(seed);
          const auto [it, fresh] = made_by.emplace(item.id, entry);
          if (!fresh)
            source_.fail(scene.origin, scene.origin_key,
                         "makes the same item as " + it->second + " (" + entry + ")");
          spec.items.push_back(std::move(item));
        }
      }
    }
  }

  // What the files an item reads hold, so that an edited mesh or model makes a new item.
  std::string inputs_text(const sessions::SessionSpec& s) {
    std::string text;
    const auto add = [&](const fs::path& path) {
      if (path.empty()) return;
      auto known = content_ids_.find(path);  // each file read once, however many items use it
      if (known == content_ids_.end())
        known = content_ids_.emplace(path, stable_id(read_file(path))).first;
      text.append(1, '\0').append(known->second);
    };
    for (const auto& object : s.scene.objects) add(object.mesh);
    add(s.sampler.grasps);
    for (const sessions::ScorerSpec* scorer : {&s.scorer, &s.compare_scorer}) {
      if (scorer == &s.compare_scorer && !s.compare) continue;
      add(scorer->model);
      add(scorer->predictions);
    }
    return text;
  }

  std::vector<SceneChoice> read_objects(const YAML::Node& node) {
    std::vector<SceneChoice> choices;
    if (!node) {
      // The template's own scene, as one item per scorer and seed.
      if (!std::as_const(template_)["scene"])
        throw Error(source_.file.string() +
                    ": objects: missing: list meshes or scene files, or give a session with a "
                    "scene");
      choices.push_back({std::as_const(template_)["scene"],
                         template_from_file_ ? template_file_.stem().string() : "scene",
                         std::nullopt, template_, "session.scene"});
      return choices;
    }
    if (!node.IsSequence() || node.size() == 0)
      source_.fail(node, "objects", "expected a list of at least one mesh or scene entry");
    const YAML::Node base_scene = std::as_const(template_)["scene"]
                                      ? copy_without(std::as_const(template_)["scene"], {"objects"})
                                      : YAML::Node(YAML::NodeType::Map);
    std::vector<std::pair<fs::path, SceneChoice>> meshes;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string at = indexed("objects", i);
      const YAML::Node entry = mapping(source_, node[i], at);
      if (entry["scene"]) {
        check_keys(source_, entry, at, {"scene"});
        const fs::path file = absolute_from(
            source_.file, scalar(source_, entry["scene"], at + ".scene", "a file path"));
        choices.push_back({rebased_scene(file), file.stem().string(), std::nullopt, node[i], at});
        continue;
      }
      if (!entry["mesh"]) source_.fail(entry, at, "expected a 'mesh:' (a glob) or a 'scene:' file");
      const std::string pattern =
          scalar(source_, entry["mesh"], at + ".mesh", "a file path or glob");
      const std::vector<fs::path> files =
          expand_glob(source_, entry["mesh"], at + ".mesh", absolute_from(source_.file, pattern));
      if (entry["name"] && files.size() > 1)
        source_.fail(entry["name"], at + ".name",
                     "one name for the " + std::to_string(files.size()) + " meshes of '" + pattern +
                         "': leave it out (each mesh is named by its file)");
      const std::vector<std::optional<int>> poses = read_poses(entry["stable_pose"], at);
      for (const fs::path& file : files) {
        for (const std::optional<int>& pose : poses) {
          YAML::Node object = copy_without(entry, {"mesh", "stable_pose"});
          object["mesh"] = file.string();
          if (pose) object["stable_pose"] = *pose;
          YAML::Node scene = copy_without(base_scene, {});
          YAML::Node objects(YAML::NodeType::Sequence);
          objects.push_back(object);
          scene["objects"] = objects;
          const std::string name = entry["name"] ? entry["name"].Scalar() : std::string();
          meshes.push_back({file, {scene, name, pose.value_or(0), node[i], at}});
        }
      }
    }
    name_meshes(meshes);
    for (auto& [file, choice] : meshes) {
      // Under a session file's template the items are read as that file: the object's keys are
      // checked first here, so that a message names the batch file's line. An inline template
      // is the batch file already.
      if (template_from_file_) {
        YAML::Node probe(YAML::NodeType::Map);
        probe["scene"] = choice.scene;
        sessions::read_session_node(probe, source_.file);
      }
      choices.push_back(std::move(choice));
    }
    return choices;
  }

  // Each mesh is named by its file's stem, or by its file name where two stems are the same.
  static void name_meshes(std::vector<std::pair<fs::path, SceneChoice>>& meshes) {
    std::map<std::string, std::set<fs::path>> by_stem;
    for (const auto& [file, choice] : meshes) by_stem[file.stem().string()].insert(file);
    for (auto& [file, choice] : meshes) {
      if (!choice.object.empty()) continue;
      const auto& same = by_stem[file.stem().string()];
      choice.object = same.size() > 1 ? file.filename().string() : file.stem().string();
      choice.scene["objects"][0]["name"] = choice.object;
    }
  }

  std::vector<std::optional<int>> read_poses(const YAML::Node& node, const std::string& at) {
    if (!node) return {std::nullopt};
    std::vector<std::optional<int>> poses;
    const auto read = [&](const YAML::Node& n, const std::string& key) {
      try {
        const int pose = n.as<int>();
        if (pose < 0) throw YAML::Exception(n.Mark(), "negative");
        poses.emplace_back(pose);
      } catch (const YAML::Exception&) {
        source_.fail(n, key, "expected a stable-pose index (an integer >= 0) or a list of them");
      }
    };
    if (node.IsSequence()) {
      if (node.size() == 0) source_.fail(node, at + ".stable_pose", "expected at least one pose");
      for (std::size_t i = 0; i < node.size(); ++i) read(node[i], indexed(at + ".stable_pose", i));
    } else {
      read(node, at + ".stable_pose");
    }
    return poses;
  }

  // The scorer mappings, model and predictions paths made absolute; one null node (the
  // template's scorer) when none are listed.
  std::vector<YAML::Node> read_scorers(const YAML::Node& node) {
    if (!node) return {YAML::Node()};
    if (!node.IsSequence() || node.size() == 0)
      source_.fail(node, "scorers", "expected a list of at least one scorer (the keys of scorer:)");
    std::vector<YAML::Node> scorers;
    std::set<std::string> names;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string at = indexed("scorers", i);
      YAML::Node scorer = copy_without(mapping(source_, node[i], at), {});
      for (const auto& [section, key] : {std::pair{"onnx", "model"}, {"predictions", "file"}}) {
        const YAML::Node part = scorer[section];
        if (!part || !part.IsMap() || !part[key] || !part[key].IsScalar() ||
            part[key].Scalar().empty())
          continue;
        YAML::Node rebased = copy_without(part, {key});
        rebased[key] = absolute_from(source_.file, part[key].Scalar()).string();
        scorer[section] = rebased;
      }
      YAML::Node probe(YAML::NodeType::Map);
      probe["scene"] = sample_scene_;
      probe["scorer"] = scorer;
      const std::string name =
          sessions::read_session_node(probe, source_.file).scorer.display_name();
      if (!names.insert(name).second)
        source_.fail(node[i], at + ".name",
                     "'" + name + "' names two scorers: give each its own name");
      scorers.push_back(scorer);
    }
    return scorers;
  }

  std::size_t read_parts(const YAML::Node& node, const std::string& at) const {
    try {
      const long long parts = node.as<long long>();
      if (parts >= 2 && parts <= static_cast<long long>(kMaxParts))
        return static_cast<std::size_t>(parts);
    } catch (const YAML::Exception&) {
    }
    source_.fail(node, at,
                 "expected the number of parts of the audit, an integer in [2, " +
                     std::to_string(kMaxParts) + "]");
  }

  std::vector<std::uint64_t> read_seeds(const YAML::Node& node) {
    if (!node) {
      std::uint64_t seed = 0;
      if (std::as_const(template_)["seed"])
        seed = std::as_const(template_)["seed"].as<std::uint64_t>(0);
      return {seed};
    }
    if (!node.IsSequence() || node.size() == 0)
      source_.fail(node, "seeds", "expected a list of at least one seed (integers >= 0)");
    std::vector<std::uint64_t> seeds;
    for (std::size_t i = 0; i < node.size(); ++i) {
      std::uint64_t seed = 0;
      try {
        seed = node[i].as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        source_.fail(node[i], indexed("seeds", i), "expected a seed (an integer >= 0)");
      }
      if (std::find(seeds.begin(), seeds.end(), seed) != seeds.end())
        source_.fail(node[i], indexed("seeds", i), "given twice");
      seeds.push_back(seed);
    }
    return seeds;
  }

  void add_commands(const YAML::Node& node, const std::string& key, const std::string& subcommand,
                    const std::vector<ItemOption>& options, ItemKind kind, BatchSpec& spec) {
    if (!node.IsSequence() || node.size() == 0)
      source_.fail(node, key, "expected a list of at least one " + subcommand);
    std::vector<std::string> known;
    for (const auto& o : options) known.push_back(o.key);
    std::map<std::string, std::string> made_by;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string at = indexed(key, i);
      const YAML::Node entry = mapping(source_, node[i], at);
      check_keys(source_, entry, at, known);
      BatchItem item;
      item.kind = kind;
      item.arguments = {subcommand};
      std::string inputs;
      std::size_t parts = 0;
      for (const ItemOption& o : options) {
        const YAML::Node value = entry[o.key];
        if (!value) {
          if (o.required) source_.fail(entry, at + "." + o.key, "missing");
          continue;
        }
        const std::string where = at + "." + o.key;
        std::string text;
        if (o.list && value.IsSequence()) {
          std::vector<std::string> parts;
          for (std::size_t j = 0; j < value.size(); ++j)
            parts.push_back(scalar(source_, value[j], indexed(where, j), "a name"));
          text = join(parts);
          text.erase(std::remove(text.begin(), text.end(), ' '), text.end());
        } else {
          text = scalar(source_, value, where, o.path ? "a path" : "a value");
        }
        if (o.path) {
          const fs::path path = absolute_from(source_.file, text);
          std::error_code ec;
          if (!fs::exists(path, ec))
            source_.fail(value, where, "'" + path.string() + "' does not exist");
          text = path.string();
          inputs.append(fs::is_regular_file(path, ec) ? stable_id(read_file(path))
                                                      : listing_id(path));
        }
        if (o.key == "dataset" && kind == ItemKind::kAudit) {
          item.arguments.insert(item.arguments.begin() + 1, text);
          item.object = fs::path(text).filename().string();
          continue;
        }
        if (o.key == "name") {
          item.object = text;
          continue;
        }
        if (o.key == "parts") {
          parts = read_parts(value, where);
          continue;
        }
        if (o.flag) {
          if (value.as<bool>(false)) item.arguments.push_back("--" + o.key);
          continue;
        }
        item.arguments.push_back("--" + o.key);
        item.arguments.push_back(text);
      }
      if (item.object.empty()) item.object = fs::path(entry["pred"].Scalar()).stem().string();
      std::string all;
      for (const auto& a : item.arguments) all.append(a).append(1, '\0');
      // An audit in parts is not the same item as the audit in one piece.
      if (parts > 0) all.append("parts ").append(std::to_string(parts));
      item.id = stable_id(all + inputs);
      const auto [it, fresh] = made_by.emplace(item.id, at);
      if (!fresh) source_.fail(node[i], at, "the same " + subcommand + " as " + it->second);
      if (parts == 0) {
        spec.items.push_back(std::move(item));
        continue;
      }
      // The audit in parts (`audit --shard I/N`), joined by `audit merge` when the report is
      // written; the whole audit's id names the group.
      for (std::size_t part = 0; part < parts; ++part) {
        BatchItem piece = item;
        piece.kind = ItemKind::kAuditPart;
        piece.group = item.id;
        piece.part = Shard{part, parts}.text();
        piece.arguments.push_back("--shard");
        piece.arguments.push_back(piece.part);
        piece.id = stable_id(all + inputs + piece.part);
        spec.items.push_back(std::move(piece));
      }
    }
  }

  Source source_;
  fs::path template_file_;
  YAML::Node template_;
  bool template_from_file_ = false;
  YAML::Node sample_scene_;  // a scene to check scorers against: the first object's
  std::map<fs::path, std::string> content_ids_;  // input file -> the id of its contents
};

}  // namespace

const char* item_kind_name(ItemKind kind) {
  switch (kind) {
    case ItemKind::kSession:
      return "session";
    case ItemKind::kAudit:
      return "audit";
    case ItemKind::kConfusion:
      return "confusion";
    case ItemKind::kAuditPart:
      return "audit part";
  }
  return "";
}

std::string describe_item(const BatchItem& item) {
  std::string text = item.kind == ItemKind::kSession ? std::string()
                                                     : std::string(item_kind_name(item.kind)) + " ";
  text.append(item.object);
  if (!item.part.empty()) text.append(", part ").append(item.part);
  if (item.pose) text.append(", pose ").append(std::to_string(*item.pose));
  if (!item.scorer.empty()) text.append(", ").append(item.scorer);
  if (item.seed) text.append(", seed ").append(std::to_string(*item.seed));
  return text;
}

BatchSpec read_batch_file(const fs::path& path) { return BatchReader(path).read(); }

}  // namespace graspscope::batch
