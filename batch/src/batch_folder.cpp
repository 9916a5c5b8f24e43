#include "graspscope/batch/batch_folder.hpp"

#include <functional>
#include <system_error>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"

namespace graspscope::batch {
namespace fs = std::filesystem;
namespace {

void write_if_changed(const fs::path& path, const std::string& text) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    try {
      if (read_file(path) == text) return;
    } catch (const std::exception&) {
      // unreadable: replaced below
    }
  }
  write_file_atomically(path, text);
}

ItemKind kind_named(const std::string& name, const fs::path& plan) {
  for (const ItemKind k :
       {ItemKind::kSession, ItemKind::kAudit, ItemKind::kConfusion, ItemKind::kAuditPart})
    if (name == item_kind_name(k)) return k;
  throw Error(plan.string() + ": items: unknown kind '" + name + "'");
}

}  // namespace

void write_plan(const BatchSpec& spec, const BatchFolder& folder) {
  nlohmann::json items = nlohmann::json::array();
  for (const BatchItem& item : spec.items) {
    nlohmann::json j{{"id", item.id},
                     {"kind", item_kind_name(item.kind)},
                     {"object", item.object},
                     {"scorer", item.scorer},
                     {"pose", item.pose ? nlohmann::json(*item.pose) : nlohmann::json()},
                     {"seed", item.seed ? nlohmann::json(*item.seed) : nlohmann::json()},
                     {"arguments", item.arguments},
                     {"group", item.group},
                     {"part", item.part}};
    items.push_back(std::move(j));
    if (item.kind == ItemKind::kSession) write_if_changed(folder.spec(item.id), item.session_yaml);
  }
  const nlohmann::json plan{{"schema", kPlanSchema},
                            {"batch_file", fs::absolute(spec.file).lexically_normal().string()},
                            {"items", items}};
  write_if_changed(folder.plan(), plan.dump(2) + "\n");
}

std::vector<BatchItem> read_plan(const BatchFolder& folder) {
  const nlohmann::json plan = read_json_file(folder.plan());
  if (!has_schema(plan, kPlanSchema) || !plan.contains("items") || !plan["items"].is_array())
    throw Error(folder.plan().string() + ": not a batch folder's plan (schema " + kPlanSchema +
                ")");
  std::vector<BatchItem> items;
  try {
    for (const auto& j : plan["items"]) {
      BatchItem item;
      item.id = j.at("id").get<std::string>();
      item.kind = kind_named(j.at("kind").get<std::string>(), folder.plan());
      item.object = j.at("object").get<std::string>();
      item.scorer = j.at("scorer").get<std::string>();
      if (!j.at("pose").is_null()) item.pose = j["pose"].get<int>();
      if (!j.at("seed").is_null()) item.seed = j["seed"].get<std::uint64_t>();
      item.arguments = j.at("arguments").get<std::vector<std::string>>();
      item.group = j.at("group").get<std::string>();
      item.part = j.at("part").get<std::string>();
      items.push_back(std::move(item));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(folder.plan().string() + ": items: " + e.what());
  }
  return items;
}

fs::path planned_batch_file(const BatchFolder& folder) {
  const nlohmann::json plan = read_json_file(folder.plan());
  if (!has_schema(plan, kPlanSchema) || !plan.contains("batch_file") ||
      !plan["batch_file"].is_string())
    throw Error(folder.plan().string() + ": not a batch folder's plan (schema " + kPlanSchema +
                ")");
  return plan["batch_file"].get<std::string>();
}

std::vector<std::string> item_command(const BatchItem& item, const BatchFolder& folder) {
  std::vector<std::string> command;
  if (item.kind == ItemKind::kSession)
    command = {"run", folder.spec(item.id).string()};
  else
    command = item.arguments;
  command.push_back("--out");
  command.push_back(folder.item(item.id).string());
  return command;
}

bool output_complete(const fs::path& dir, const std::string& subcommand,
                     const std::function<bool(const nlohmann::json&)>& made_by_check) {
  std::error_code ec;
  if (!fs::is_regular_file(dir / "manifest.json", ec)) return false;
  try {
    const nlohmann::json manifest = read_json_file(dir / "manifest.json");
    const nlohmann::json& made_by = manifest.at("made_by");
    if (made_by.at("subcommand") != subcommand) return false;
    if (made_by_check && !made_by_check(made_by)) return false;
    for (const auto& artifact : manifest.at("artifacts"))
      if (!fs::is_regular_file(dir / artifact.at("path").get<std::string>(), ec)) return false;
  } catch (const std::exception&) {
    return false;  // unreadable or not a manifest: the output is made again
  }
  return true;
}

bool item_complete(const BatchItem& item, const BatchFolder& folder) {
  if (item.kind != ItemKind::kSession)
    return output_complete(folder.item(item.id), item.arguments.front());
  // Its spec by name (specs/ID.yaml), so that a batch folder moved elsewhere stays complete.
  const fs::path spec_name = folder.spec(item.id).filename();
  return output_complete(folder.item(item.id), "run", [&](const nlohmann::json& made_by) {
    const fs::path spec = made_by.at("options").value("session", std::string());
    return spec.filename() == spec_name && spec.parent_path().filename() == "specs";
  });
}

void write_failure(const BatchFolder& folder, const std::string& id, const ItemFailure& failure) {
  write_json_file(folder.failure(id), nlohmann::json{{"id", id},
                                                     {"exit_code", failure.exit_code},
                                                     {"message", failure.message},
                                                     {"seconds", failure.seconds}});
}

std::optional<ItemFailure> read_failure(const BatchFolder& folder, const std::string& id) {
  std::error_code ec;
  if (!fs::is_regular_file(folder.failure(id), ec)) return std::nullopt;
  try {
    const nlohmann::json j = read_json_file(folder.failure(id));
    return ItemFailure{j.at("exit_code").get<int>(), j.at("message").get<std::string>(),
                       j.at("seconds").get<double>()};
  } catch (const std::exception& e) {
    return ItemFailure{1, folder.failure(id).string() + ": unreadable: " + e.what(), 0};
  }
}

}  // namespace graspscope::batch
