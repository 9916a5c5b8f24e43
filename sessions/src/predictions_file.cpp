#include "predictions_file.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"

namespace graspscope::sessions {
namespace {

struct Row {
  std::vector<double> values;
  bool p_positive = false;  // a one-column file: [1 - p, p], probabilities whatever was said
};
using Rows = std::map<std::int64_t, Row>;

Rows read_npy_rows(const std::filesystem::path& path) {
  const NpyArray array = read_npy(path);
  if (array.type != NpyType::kFloat32 && array.type != NpyType::kFloat64)
    throw_file_error(path, "predictions must be float32 or float64");
  if (array.shape.empty() || array.shape.size() > 2)
    throw_file_error(path, "predictions must be N x K (or an N-vector of p(positive))");
  const std::size_t n = array.shape[0];
  const bool vector = array.shape.size() == 1;
  const std::size_t k = vector ? 1 : array.shape[1];
  std::vector<double> values;
  if (array.type == NpyType::kFloat32) {
    const auto v = array.values<float>();
    values.assign(v.begin(), v.end());
  } else {
    const auto v = array.values<double>();
    values.assign(v.begin(), v.end());
  }
  Rows rows;
  for (std::size_t i = 0; i < n; ++i) {
    Row row{{values.begin() + i * k, values.begin() + (i + 1) * k}, vector};
    if (vector) row.values = {1.0 - row.values[0], row.values[0]};
    rows[static_cast<std::int64_t>(i)] = std::move(row);
  }
  return rows;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) {
    const auto first = cell.find_first_not_of(" \t\r");
    const auto last = cell.find_last_not_of(" \t\r");
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  return cells;
}

double parse_number(const std::string& text, const std::filesystem::path& path, int line) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    throw_file_error(path,
                     "line " + std::to_string(line) + ": '" + text + "' is not a finite number");
  return value;
}

Rows read_csv_rows(const std::filesystem::path& path) {
  std::stringstream text(read_file(path));
  std::string line;
  if (!std::getline(text, line)) throw_file_error(path, "empty predictions file");
  const std::vector<std::string> header = split_csv_line(line);
  int id_column = -1;
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == "id") id_column = static_cast<int>(c);
  if (id_column < 0)
    throw_file_error(path, "line 1: the header must name an 'id' column (e.g. id,p0,p1,...)");
  if (header.size() < 2) throw_file_error(path, "line 1: no value columns after 'id'");
  Rows rows;
  for (int number = 2; std::getline(text, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size())
      throw_file_error(path, "line " + std::to_string(number) + ": " +
                                 std::to_string(cells.size()) + " cells, the header has " +
                                 std::to_string(header.size()));
    const double id = parse_number(cells[id_column], path, number);
    // Below 2^53 every integer is exact, and the cast to int64 defined (1e69 was neither).
    if (id != std::floor(id) || id < 0 || id > 9007199254740992.0)
      throw_file_error(path,
                       "line " + std::to_string(number) + ": id must be an integer in 0 .. 2^53");
    Row row;
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (static_cast<int>(c) != id_column)
        row.values.push_back(parse_number(cells[c], path, number));
    if (header.size() == 2) row = {{1.0 - row.values[0], row.values[0]}, true};
    if (!rows.emplace(static_cast<std::int64_t>(id), std::move(row)).second)
      throw_file_error(path, "line " + std::to_string(number) + ": grasp id " +
                                 std::to_string(static_cast<std::int64_t>(id)) + " repeats");
  }
  return rows;
}

}  // namespace

std::vector<Quality> read_predictions(const std::filesystem::path& path,
                                      const std::vector<std::int64_t>& grasp_ids,
                                      ModelOutputs outputs) {
  const std::string ext = path.extension().string();
  Rows rows;
  if (ext == ".npy") {
    rows = read_npy_rows(path);
  } else if (ext == ".csv") {
    rows = read_csv_rows(path);
  } else {
    throw_file_error(path, "predictions must be a .npy or .csv file");
  }
  std::vector<Quality> qualities;
  for (std::int64_t id : grasp_ids) {
    const auto row = rows.find(id);
    if (row == rows.end())
      throw_file_error(path, "no prediction for grasp id " + std::to_string(id) +
                                 " (the file has " + std::to_string(rows.size()) + ")");
    const std::string source = path.string() + ": grasp id " + std::to_string(id);
    const ModelOutputs kind = row->second.p_positive ? ModelOutputs::kProbabilities : outputs;
    qualities.push_back(quality_from_outputs(row->second.values, kind, source));
  }
  return qualities;
}

}  // namespace graspscope::sessions
