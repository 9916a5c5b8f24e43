#include "graspscope/batch/batch_summary.hpp"

#include <sys/wait.h>

#include <numeric>
#include <system_error>

#include "child_process.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"

namespace graspscope::batch {
namespace fs = std::filesystem;
namespace {

std::optional<nlohmann::json> read_if_there(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  return read_json_file(path);
}

// What a finished session's results.json says; Error naming the file when it lacks a key.
void read_session_results(const fs::path& dir, exporting::BatchRow& row) {
  const fs::path file = dir / "results.json";
  const nlohmann::json results = read_json_file(file);
  try {
    const nlohmann::json& best = results.at("best");
    row.best_expected = best.at("expected").get<double>();
    row.best_class = best.at("class").get<int>();
    const nlohmann::json& iterations = results.at("iterations");
    row.grasps_sampled = iterations.at(0).at("candidates").size();
    for (const auto& iteration : iterations) {
      double sum = 0;
      std::size_t elites = 0;
      for (const auto& c : iteration.at("candidates")) {
        if (!c.at("elite").get<bool>()) continue;
        sum += c.at("expected").get<double>();
        ++elites;
      }
      // The last iteration refits nothing: its elites are not marked.
      if (elites > 0) row.elite_expected.push_back(sum / static_cast<double>(elites));
    }
    for (const auto& w : results.at("warnings")) row.warnings.push_back(w.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw Error(file.string() + ": not a complete results file: " + e.what());
  }
}

void read_confusion_metrics(const fs::path& dir, exporting::BatchRow& row) {
  const fs::path file = dir / "metrics.json";
  const nlohmann::json metrics = read_json_file(file);
  try {
    row.accuracy = metrics.at("accuracy").get<double>();
    row.mae = metrics.at("mae").get<double>();
    row.off_by_one = metrics.at("off_by_one").get<double>();
    row.qwk = metrics.at("qwk").get<double>();
    row.samples = metrics.at("samples").get<std::size_t>();
    for (const auto& w : metrics.value("warnings", nlohmann::json::array()))
      row.warnings.push_back(w.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw Error(file.string() + ": not a complete metrics file: " + e.what());
  }
  std::error_code ec;
  if (fs::is_regular_file(dir / "confusion.png", ec)) row.figure = row.folder / "confusion.png";
}

void read_audit(const fs::path& dir, exporting::BatchRow& row) {
  const fs::path file = dir / "audit.json";
  const nlohmann::json audit = read_json_file(file);
  try {
    row.datapoints = audit.at("count").get<std::uint64_t>();
    row.damaged_shards = audit.at("damaged").size();
    row.positives = audit.at("positives").get<std::uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(file.string() + ": not a complete audit file: " + e.what());
  }
}

exporting::BatchRow row_of(const BatchItem& item) {
  exporting::BatchRow row;
  row.id = item.id;
  row.kind = item_kind_name(item.kind);
  row.object = item.object;
  row.scorer = item.scorer;
  row.description = describe_item(item);
  row.pose = item.pose;
  row.seed = item.seed;
  return row;
}

// What a finished output says, or why it failed, or that it has not run.
void read_state(ItemKind kind, const std::string& id, bool complete, const fs::path& dir,
                const BatchFolder& folder, exporting::BatchRow& row) {
  if (complete) {
    row.state = "done";
    if (const auto timings = read_if_there(dir / "timings.json"))
      row.seconds = timings->value("total_seconds", 0.0);
    if (kind == ItemKind::kSession) {
      read_session_results(dir, row);
      row.thumbnail = row.folder / "grasps.png";
    } else if (kind == ItemKind::kConfusion) {
      read_confusion_metrics(dir, row);
    } else if (kind == ItemKind::kAudit) {
      read_audit(dir, row);
    }
  } else if (const auto failure = read_failure(folder, id)) {
    row.state = "failed";
    row.failure = failure->message;
    row.exit_code = failure->exit_code;
    row.seconds = failure->seconds;
  } else {
    row.state = "missing";
  }
}

// The parts of one audit given `parts: N`, as the plan lists them (one after another).
struct AuditParts {
  std::string group, object;
  std::vector<std::string> folders;
  bool complete = true;  // every part's folder is complete
};

// The whole audit of parts: joined by `graspscope audit merge` into merged/GROUP once every part
// is complete (and kept: the parts of a group never change), else not run.
exporting::BatchRow merged_audit(const AuditParts& parts, const BatchFolder& folder,
                                 const fs::path& executable) {
  BatchItem whole;
  whole.kind = ItemKind::kAudit;
  whole.id = parts.group;
  whole.object = parts.object;
  exporting::BatchRow row = row_of(whole);
  row.folder = fs::path("merged") / parts.group;
  const fs::path dir = folder.merged(parts.group);
  bool complete = output_complete(dir, "audit merge");
  if (!complete && parts.complete) {
    std::vector<std::string> command = {executable.string(), "audit", "merge"};
    command.insert(command.end(), parts.folders.begin(), parts.folders.end());
    command.insert(command.end(), {"--out", dir.string()});
    std::error_code ec;
    fs::remove(folder.failure(whole.id), ec);
    const Captured merge = run_captured(command, "");
    write_file_atomically(folder.log(whole.id), merge.out);
    complete = merge.exited_with(0) && output_complete(dir, "audit merge");
    if (!complete)
      write_failure(
          folder, whole.id,
          {WIFEXITED(merge.status) ? WEXITSTATUS(merge.status) : 1, reason_line(merge.out), 0.0});
  }
  read_state(ItemKind::kAudit, whole.id, complete, dir, folder, row);
  return row;
}

}  // namespace

exporting::BatchReport collect_batch_report(const BatchFolder& folder, const fs::path& executable) {
  exporting::BatchReport report;
  report.title = "graspscope batch " + planned_batch_file(folder).filename().string();
  const std::vector<BatchItem> items = read_plan(folder);
  AuditParts parts;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const BatchItem& item = items[i];
    exporting::BatchRow row = row_of(item);
    row.folder = fs::path("items") / item.id;
    const bool complete = item_complete(item, folder);
    read_state(item.kind, item.id, complete, folder.item(item.id), folder, row);
    report.rows.push_back(std::move(row));
    if (item.kind != ItemKind::kAuditPart) continue;
    if (parts.group != item.group) parts = AuditParts{item.group, item.object, {}, true};
    parts.folders.push_back(folder.item(item.id).string());
    parts.complete = parts.complete && complete;
    // After an audit's last part: the whole audit, its parts joined.
    if (i + 1 == items.size() || items[i + 1].group != item.group)
      report.rows.push_back(merged_audit(parts, folder, executable));
  }
  return report;
}

void write_batch_folder_report(const BatchFolder& folder, const fs::path& executable) {
  const exporting::BatchReport report = collect_batch_report(folder, executable);
  Manifest manifest("batch", nlohmann::json::object(), std::nullopt);
  manifest.begin(folder.dir);
  exporting::write_batch_report(report, folder.dir, manifest);
  manifest.write(folder.dir);
}

}  // namespace graspscope::batch
