#include "run_catalogue.hpp"

#include <algorithm>
#include <chrono>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"

namespace graspscope::serve {
namespace fs = std::filesystem;
namespace {

constexpr int kMaxDepth = 8;  // folders below a root that are walked

std::string kind_of(const std::string& subcommand) {
  if (subcommand == "run" || subcommand == "demo") return "session";
  return subcommand;
}

// The file whose change means the folder's summary must be read again.
fs::path main_file(const fs::path& folder, const std::string& kind) {
  if (kind == "session") return folder / "results.json";
  if (kind == "audit") return folder / "audit.json";
  if (kind == "confusion") return folder / "metrics.json";
  if (kind == "sample") return folder / "grasps.json";
  if (kind == "score") return folder / "qualities.json";
  if (kind == "batch") return folder / "summary.json";
  return folder / "manifest.json";
}

nlohmann::json session_summary(const nlohmann::json& r) {
  std::size_t candidates = 0;
  for (const auto& it : r.at("iterations")) candidates += it.at("candidates").size();
  nlohmann::json s = {{"seed", r.value("seed", nlohmann::json(nullptr))},
                      {"best_E", r.at("best").at("expected")},
                      {"best_class", r.at("best").at("class")},
                      {"scorer", r.at("scorer").at("name")},
                      {"iterations", r.at("iterations").size()},
                      {"candidates", candidates},
                      {"objects", r.value("objects", nlohmann::json::array()).size()},
                      {"warnings", r.value("warnings", nlohmann::json::array()).size()}};
  if (const auto& c = r.at("comparison"); !c.is_null()) {
    s["compared"] = c.at("scorer").at("name");
    s["compared_best_E"] = c.at("best").at("expected");
  }
  return s;
}

nlohmann::json audit_summary(const nlohmann::json& a) {
  return {{"dataset", a.value("dataset", "")},
          {"metric", a.value("metric", "")},
          {"count", a.value("count", 0)},
          {"shards", a.value("shards", 0)},
          {"collisions", a.value("collisions", 0)},
          {"positives", a.value("positives", 0)},
          {"damaged", a.value("damaged", nlohmann::json::array()).size()}};
}

// A batch's items by state (batch/batch_summary.hpp writes summary.json).
nlohmann::json batch_summary(const nlohmann::json& b) {
  nlohmann::json s = {
      {"title", b.value("title", "")}, {"items", 0}, {"done", 0}, {"failed", 0}, {"missing", 0}};
  for (const auto& item : b.at("items")) {
    s["items"] = s["items"].get<int>() + 1;
    const std::string state = item.value("state", "missing");
    if (s.contains(state)) s[state] = s[state].get<int>() + 1;
  }
  return s;
}

nlohmann::json confusion_summary(const nlohmann::json& m) {
  if (m.contains("models")) {
    nlohmann::json models = nlohmann::json::array();
    for (const auto& model : m.at("models"))
      models.push_back({{"name", model.value("name", "")},
                        {"accuracy", model.value("accuracy", nlohmann::json(nullptr))},
                        {"qwk", model.value("qwk", nlohmann::json(nullptr))}});
    return {{"models", models}, {"samples", m.at("models").at(0).value("samples", 0)}};
  }
  return {{"samples", m.value("samples", 0)},
          {"accuracy", m.value("accuracy", nlohmann::json(nullptr))},
          {"qwk", m.value("qwk", nlohmann::json(nullptr))},
          {"warnings", m.value("warnings", nlohmann::json::array()).size()}};
}

// Shards and fields of a tensors/ folder from the file names alone.
nlohmann::json dataset_summary(const fs::path& tensors) {
  std::map<std::string, std::size_t> fields;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(tensors, ec)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".npz" || name.size() < 11) continue;
    const std::string stem = e.path().stem().string();  // FIELD_NNNNN
    const std::size_t underscore = stem.rfind('_');
    if (underscore == std::string::npos) continue;
    ++fields[stem.substr(0, underscore)];
  }
  std::size_t shards = 0;
  nlohmann::json names = nlohmann::json::array();
  for (const auto& [field, count] : fields) {
    names.push_back(field);
    shards = std::max(shards, count);
  }
  return {{"fields", names}, {"shards", shards}};
}

std::int64_t seconds(fs::file_time_type t) {
  // GCC 12 has no clock_cast: the file clock's offset from the system clock, taken now.
  const auto system = std::chrono::system_clock::now() +
                      std::chrono::duration_cast<std::chrono::system_clock::duration>(
                          t - fs::file_time_type::clock::now());
  return std::chrono::duration_cast<std::chrono::seconds>(system.time_since_epoch()).count();
}

}  // namespace

bool CatalogueEntry::has_artifact(const std::string& path) const {
  return std::any_of(artifacts.begin(), artifacts.end(),
                     [&](const Artifact& a) { return a.path == path; });
}

RunCatalogue::RunCatalogue(std::vector<fs::path> roots) {
  for (const fs::path& root : roots) {
    std::error_code ec;
    if (!fs::is_directory(root, ec)) throw_file_error(root, "is not a folder to serve");
    roots_.push_back(fs::canonical(root));
  }
  GS_CHECK(!roots_.empty(), "at least one root");
}

bool RunCatalogue::inside_roots(const fs::path& path) const {
  return std::any_of(roots_.begin(), roots_.end(), [&](const fs::path& root) {
    const auto [r, p] = std::mismatch(root.begin(), root.end(), path.begin(), path.end());
    return r == root.end();
  });
}

std::optional<CatalogueEntry> RunCatalogue::entry_for(const fs::path& folder,
                                                      const fs::path& root) {
  std::error_code ec;
  CatalogueEntry e;
  e.folder = folder;
  e.id = stable_id(folder.string());
  const fs::path relative = folder.lexically_relative(root.parent_path());
  e.name = relative.string();
  const bool dataset = fs::is_directory(folder / "tensors", ec);
  nlohmann::json manifest;
  if (!dataset) {
    try {
      manifest = read_json_file(folder / "manifest.json");
      e.kind = kind_of(manifest.at("made_by").at("subcommand").get<std::string>());
    } catch (const std::exception& error) {
      e.kind = "broken";
      e.summary = {{"error", error.what()}};
      return e;
    }
  } else {
    e.kind = "dataset";
  }
  const fs::path main = dataset ? folder / "tensors" : main_file(folder, e.kind);
  const auto modified = fs::last_write_time(main, ec);
  if (ec) return std::nullopt;  // removed while the walk ran
  if (const auto cached = cache_.find(folder);
      cached != cache_.end() && cached->second.modified == modified)
    return cached->second.entry;
  e.modified = seconds(modified);
  try {
    if (dataset) {
      e.summary = dataset_summary(folder / "tensors");
      if (fs::exists(folder / "config.json", ec))
        e.identity = stable_id(read_file(folder / "config.json"));
    } else {
      for (const auto& a : manifest.at("artifacts"))
        e.artifacts.push_back({a.at("path").get<std::string>(), a.value("kind", "")});
      e.summary = {{"seed", manifest.at("made_by").value("seed", nlohmann::json(nullptr))}};
      if (e.kind == "session") {
        const std::string text = read_file(main);
        e.identity = stable_id(text);
        e.summary = session_summary(nlohmann::json::parse(text));
      }
      if (e.kind == "audit") e.summary = audit_summary(read_json_file(main));
      if (e.kind == "confusion") e.summary = confusion_summary(read_json_file(main));
      if (e.kind == "batch") e.summary = batch_summary(read_json_file(main));
      if (e.kind == "sample" || e.kind == "score") {
        const nlohmann::json j = read_json_file(main);
        const char* key = e.kind == "sample" ? "grasps" : "qualities";
        if (j.contains(key)) e.summary["count"] = j.at(key).size();
      }
    }
  } catch (const std::exception& error) {
    e.kind = "broken";
    e.summary = {{"error", error.what()}};
  }
  cache_[folder] = {modified, e};
  return e;
}

std::vector<CatalogueEntry> RunCatalogue::scan() {
  std::lock_guard lock(mutex_);
  std::vector<CatalogueEntry> found;
  for (const fs::path& root : roots_) {
    std::error_code ec;
    fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
    auto visit = [&](const fs::path& folder) {
      if (auto e = entry_for(folder, root)) found.push_back(std::move(*e));
    };
    std::error_code root_ec;
    if (fs::exists(root / "manifest.json", root_ec) || fs::is_directory(root / "tensors", root_ec))
      visit(root);
    for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      std::error_code type_ec;
      if (!it->is_directory(type_ec) || it->is_symlink(type_ec)) continue;
      const fs::path& folder = it->path();
      if (folder.filename() == "tensors" || it.depth() >= kMaxDepth) {
        it.disable_recursion_pending();
        continue;
      }
      if (fs::exists(folder / "manifest.json", type_ec) ||
          fs::is_directory(folder / "tensors", type_ec))
        visit(folder);
    }
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  found.erase(std::unique(found.begin(), found.end(),
                          [](const auto& a, const auto& b) { return a.id == b.id; }),
              found.end());
  entries_ = found;
  last_scan_ = std::chrono::steady_clock::now();
  return found;
}

std::optional<CatalogueEntry> RunCatalogue::find(const std::string& id) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    {
      std::lock_guard lock(mutex_);
      for (const CatalogueEntry& e : entries_)
        if (e.id == id) return e;
      // An unknown id walks the folders again, at most once a second, so that a flood of
      // unknown ids costs no more than a reload.
      if (std::chrono::steady_clock::now() - last_scan_ < std::chrono::seconds(1)) break;
    }
    if (attempt == 0) scan();
  }
  return std::nullopt;
}

std::optional<CatalogueEntry> RunCatalogue::dataset_at(const fs::path& folder) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(folder, ec);
  if (ec) return std::nullopt;
  const std::optional<CatalogueEntry> e = find(stable_id(canonical.string()));
  if (e && e->kind == "dataset") return e;
  return std::nullopt;
}

}  // namespace graspscope::serve
