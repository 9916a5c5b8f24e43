#include "graspscope/export/human_labels_file.hpp"

#include <charconv>
#include <cstdio>
#include <sstream>

#include "csv_cell.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

// One line's cells; Error on an unclosed quote.
std::vector<std::string> cells_of(const std::string& line, const fs::path& path, std::size_t n) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  if (quoted) throw_file_error(path, "line " + std::to_string(n) + ": a quote is not closed");
  return cells;
}

}  // namespace

void write_human_labels_csv(const std::vector<HumanLabelRow>& rows, const fs::path& path) {
  std::ostringstream out;
  out << "kind,source,source_hash,shard,row,index,run,grasp,user,value,note,tags,time\n";
  for (const HumanLabelRow& r : rows) {
    const bool datapoint = r.kind == "datapoint";
    std::string tags;
    for (const std::string& t : r.tags) tags += (tags.empty() ? "" : ";") + t;
    char time[32];
    std::snprintf(time, sizeof time, "%.3f", r.time);
    const std::string part = std::to_string(r.part), item = std::to_string(r.item);
    out << r.kind << ',' << csv_cell(r.source) << ',' << r.source_hash << ','
        << (datapoint ? part : "") << ',' << (datapoint ? item : "") << ','
        << (r.index ? std::to_string(*r.index) : "") << ',' << (datapoint ? "" : part) << ','
        << (datapoint ? "" : item) << ',' << r.user << ',' << r.value << ',' << csv_cell(r.note)
        << ',' << csv_cell(tags) << ',' << time << '\n';
  }
  write_file_atomically(path, out.str());
}

std::vector<ImportedLabel> read_imported_labels(const fs::path& path) {
  std::istringstream in(read_file(path));
  std::string line;
  std::size_t n = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) header = cells_of(line, path, n);
  }
  const auto column = [&](std::initializer_list<const char*> names) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < header.size(); ++i)
      for (const char* name : names)
        if (header[i] == name) return i;
    return std::nullopt;
  };
  const auto id = column({"id", "index"}), label = column({"label", "value"});
  const auto user = column({"user"}), note = column({"note"});
  if (!id || !label)
    throw_file_error(path,
                     "line 1: expected a header with an id (or index) and a label (or "
                     "value) column");
  std::vector<ImportedLabel> out;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = cells_of(line, path, n);
    if (cells.size() != header.size())
      throw_file_error(path, "line " + std::to_string(n) + ": " + std::to_string(cells.size()) +
                                 " cells, the header has " + std::to_string(header.size()));
    ImportedLabel l;
    l.line = n;
    const std::string& text = cells[*id];
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), l.index);
    if (ec != std::errc() || end != text.data() + text.size() || l.index < 0)
      throw_file_error(path, "line " + std::to_string(n) + ": id '" + text.substr(0, 40) +
                                 "' is not a datapoint index");
    l.value = cells[*label];
    if (user) l.user = cells[*user];
    if (note) l.note = cells[*note];
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace graspscope::exporting
