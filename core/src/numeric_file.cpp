#include "graspscope/core/numeric_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>
#include <string_view>
#include <system_error>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "graspscope/core/npz.hpp"

namespace graspscope {
namespace fs = std::filesystem;
namespace {

constexpr char kFormats[] = ".npy, .npz, .csv, .txt or no extension";

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\v\f");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\v\f");
  return text.substr(first, last - first + 1);
}

enum class Parsed { kNumber, kNotNumber, kOutOfRange };

// from_chars reads "nan", "inf" and "-inf" (any case) and is independent of the locale; a
// leading '+' (which spreadsheets write) is allowed too.
Parsed parse_number(std::string_view cell, double& value) {
  cell = trim(cell);
  if (cell.size() > 1 && cell[0] == '+' && cell[1] != '-' && cell[1] != '+') cell.remove_prefix(1);
  if (cell.empty()) return Parsed::kNotNumber;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (end != cell.data() + cell.size()) return Parsed::kNotNumber;
  if (ec == std::errc::result_out_of_range) return Parsed::kOutOfRange;
  return ec == std::errc() ? Parsed::kNumber : Parsed::kNotNumber;
}

bool is_number(std::string_view cell) {
  double ignored = 0.0;
  return parse_number(cell, ignored) == Parsed::kNumber;
}

// where: "line 7, column 'q'" or "line 7, column 2".
double number_or_throw(const fs::path& path, std::string_view cell, const std::string& where) {
  double value = 0.0;
  switch (parse_number(cell, value)) {
    case Parsed::kNumber:
      return value;
    case Parsed::kOutOfRange:
      throw_file_error(path, where + ": cell '" + std::string(trim(cell)) +
                                 "' is outside the range of a double");
    case Parsed::kNotNumber:
      break;
  }
  if (trim(cell).empty())
    throw_file_error(path, where + ": empty cell (write nan for a missing value)");
  throw_file_error(path, where + ": cell '" + std::string(cell) +
                             "' is not a number (expected a number, nan, inf or -inf)");
}

// "1 column", "3 columns".
std::string counted(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::optional<std::size_t> column_index(const std::string& key) {
  if (key.empty() || key.size() > 9 || key.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  return std::stoul(key);
}

// "'a', 'b', 'c'", the first 20 of them.
std::string name_list(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size() && i < 20; ++i) {
    text += (i == 0 ? "'" : ", '") + names[i] + "'";
  }
  if (names.size() > 20) text += ", ... (" + std::to_string(names.size()) + " in all)";
  return text;
}

struct Line {
  std::size_t number = 0;  // 1-based, counting every line of the file
  std::string_view text;
};

// The file's lines, without line ends or a UTF-8 byte order mark (spreadsheets write one).
std::vector<Line> split_lines(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<Line> lines;
  std::size_t number = 1;
  while (!text.empty()) {
    const auto end = text.find('\n');
    std::string_view line = text.substr(0, end);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({number++, line});
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return lines;
}

// One CSV line: comma-separated cells, each trimmed; a cell may be quoted ("a, b" or "say
// ""hi"""), as spreadsheets write names with commas.
std::vector<std::string> split_csv_line(std::string_view line, const fs::path& path,
                                        std::size_t number) {
  std::vector<std::string> cells;
  std::size_t i = 0;
  const std::size_t n = line.size();
  auto is_space = [&](std::size_t k) { return line[k] == ' ' || line[k] == '\t'; };
  while (true) {
    std::string cell;
    while (i < n && is_space(i)) ++i;
    if (i < n && line[i] == '"') {
      bool closed = false;
      for (++i; i < n; ++i) {
        if (line[i] != '"') {
          cell.push_back(line[i]);
        } else if (i + 1 < n && line[i + 1] == '"') {
          cell.push_back('"');
          ++i;
        } else {
          ++i;
          closed = true;
          break;
        }
      }
      if (!closed)
        throw_file_error(path,
                         "line " + std::to_string(number) + ": a quoted cell has no end quote");
      while (i < n && is_space(i)) ++i;
      if (i < n && line[i] != ',')
        throw_file_error(path, "line " + std::to_string(number) + ": text after a quoted cell");
      cell = std::string(trim(cell));
    } else {
      const std::size_t start = i;
      while (i < n && line[i] != ',') ++i;
      cell = std::string(trim(line.substr(start, i - start)));
    }
    cells.push_back(std::move(cell));
    if (i >= n) break;
    ++i;  // the comma
  }
  return cells;
}

bool is_comment(std::string_view line) {
  const std::string_view text = trim(line);
  return !text.empty() && text[0] == '#';
}

// The cells of a CSV file, checked to be rectangular, with its header when it has one.
struct CsvCells {
  std::vector<std::string> names;  // empty: no header
  std::size_t header_line = 0;
  std::vector<std::pair<std::size_t, std::vector<std::string>>> rows;  // line number, cells
  std::size_t columns() const {
    return !names.empty() ? names.size() : rows.empty() ? 0 : rows[0].second.size();
  }
};

CsvCells parse_csv(const fs::path& path) {
  const std::string text = read_file(path);
  CsvCells csv;
  std::vector<std::string>& names = csv.names;
  std::size_t& header_line = csv.header_line;
  std::optional<Line> last_comment;
  auto& rows = csv.rows;
  for (const Line& line : split_lines(text)) {
    if (trim(line.text).empty()) continue;
    if (is_comment(line.text)) {
      if (rows.empty() && names.empty()) last_comment = line;
      continue;
    }
    std::vector<std::string> cells = split_csv_line(line.text, path, line.number);
    if (rows.empty() && names.empty()) {
      if (!std::all_of(cells.begin(), cells.end(), is_number)) {
        names = std::move(cells);
        header_line = line.number;
        continue;
      }
      // np.savetxt(..., delimiter=",", header="a,b") writes the header as "# a,b".
      if (last_comment) {
        std::string_view comment = trim(last_comment->text);
        comment.remove_prefix(1);
        std::vector<std::string> candidate = split_csv_line(comment, path, last_comment->number);
        if (candidate.size() == cells.size() &&
            !std::all_of(candidate.begin(), candidate.end(), is_number)) {
          names = std::move(candidate);
          header_line = last_comment->number;
        }
      }
    }
    const std::size_t expected = !names.empty() ? names.size()
                                 : rows.empty() ? cells.size()
                                                : rows[0].second.size();
    if (cells.size() != expected) {
      const std::string like = !names.empty() ? "the header on line " + std::to_string(header_line)
                                              : "line " + std::to_string(rows[0].first);
      throw_file_error(path, "line " + std::to_string(line.number) + " has " +
                                 counted(cells.size(), "cell") + ", expected " +
                                 std::to_string(expected) + " like " + like);
    }
    rows.emplace_back(line.number, std::move(cells));
  }
  return csv;
}

std::vector<double> read_csv(const fs::path& path, const std::string& key) {
  const CsvCells csv = parse_csv(path);
  const std::vector<std::string>& names = csv.names;
  const auto& rows = csv.rows;
  const std::size_t columns = csv.columns();
  std::size_t column = 0;
  if (!names.empty()) {
    if (key.empty()) {
      if (columns != 1)
        throw_file_error(path, "has " + std::to_string(columns) + " columns (" + name_list(names) +
                                   "); choose one with a key (a column name or 0-based index)");
    } else {
      const auto found = std::find(names.begin(), names.end(), key);
      const auto index = column_index(key);
      if (found != names.end()) {
        column = static_cast<std::size_t>(found - names.begin());
      } else if (index && *index < columns) {
        column = *index;
      } else {
        throw_file_error(path, "has no column '" + key + "' (columns: " + name_list(names) + ")");
      }
    }
  } else if (key.empty()) {
    if (columns > 1)
      throw_file_error(path, "has " + std::to_string(columns) +
                                 " columns and no header line; choose one with a 0-based column "
                                 "index as key");
  } else {
    const auto index = column_index(key);
    if (!index)
      throw_file_error(path,
                       "has no header line, so key '" + key + "' must be a 0-based column index");
    if (columns > 0 && *index >= columns)
      throw_file_error(path, "column index " + key + " is out of range (the file has " +
                                 counted(columns, "column") + ")");
    column = *index;
  }

  const std::string column_name =
      !names.empty() ? "column '" + names[column] + "'" : "column " + std::to_string(column);
  std::vector<double> values;
  values.reserve(rows.size());
  for (const auto& [number, cells] : rows) {
    values.push_back(number_or_throw(path, cells[column],
                                     "line " + std::to_string(number) + ", " + column_name));
  }
  return values;
}

using TextCells = std::vector<std::pair<std::size_t, std::vector<std::string_view>>>;

// The whitespace-separated cells of a text file (views into text), checked to be rectangular.
TextCells parse_text(const fs::path& path, const std::string& text) {
  TextCells rows;  // line number, cells
  for (const Line& line : split_lines(text)) {
    std::string_view content = line.text.substr(0, line.text.find('#'));
    std::vector<std::string_view> cells;
    while (true) {
      const auto start = content.find_first_not_of(" \t\r\v\f");
      if (start == std::string_view::npos) break;
      content.remove_prefix(start);
      const auto end = std::min(content.find_first_of(" \t\r\v\f"), content.size());
      cells.push_back(content.substr(0, end));
      content.remove_prefix(end);
    }
    if (cells.empty()) continue;
    if (!rows.empty() && cells.size() != rows[0].second.size()) {
      throw_file_error(path, "line " + std::to_string(line.number) + " has " +
                                 counted(cells.size(), "column") + ", expected " +
                                 std::to_string(rows[0].second.size()) + " like line " +
                                 std::to_string(rows[0].first));
    }
    rows.emplace_back(line.number, std::move(cells));
  }
  return rows;
}

std::vector<double> read_text_columns(const fs::path& path, const std::string& key) {
  const std::string text = read_file(path);
  const TextCells rows = parse_text(path, text);
  const std::size_t columns = rows.empty() ? 0 : rows[0].second.size();
  std::size_t column = 0;
  if (key.empty()) {
    if (columns > 1)
      throw_file_error(path, "has " + std::to_string(columns) +
                                 " columns; choose one with a 0-based column index as key");
  } else {
    const auto index = column_index(key);
    if (!index) throw_file_error(path, "key '" + key + "' is not a 0-based column index");
    if (columns > 0 && *index >= columns)
      throw_file_error(path, "column index " + key + " is out of range (the file has " +
                                 counted(columns, "column") + ")");
    column = *index;
  }
  std::vector<double> values;
  values.reserve(rows.size());
  for (const auto& [number, cells] : rows) {
    values.push_back(
        number_or_throw(path, cells[column],
                        "line " + std::to_string(number) + ", column " + std::to_string(column)));
  }
  return values;
}

NpyArray read_npz_array(const fs::path& path, const std::string& key) {
  NpzEntries entries = read_npz(path);
  if (entries.empty()) throw_file_error(path, "holds no arrays");
  std::vector<std::string> names;
  for (const auto& entry : entries) names.push_back(entry.first);
  if (key.empty()) {
    if (entries.size() != 1)
      throw_file_error(path, "holds " + std::to_string(entries.size()) + " arrays (" +
                                 name_list(names) + "); choose one with a key");
    return std::move(entries[0].second);
  }
  std::string name = key;
  if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0)
    name.resize(name.size() - 4);
  for (auto& [member, array] : entries) {
    if (member == name) return std::move(array);
  }
  throw_file_error(path, "has no array '" + key + "' (arrays: " + name_list(names) + ")");
}

std::string lower_extension(const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

// An array as a table: a vector is one column, N x K is K columns, more dimensions are an error.
NumericTable table_of(const NpyArray& array, const fs::path& path) {
  if (array.shape.size() > 2)
    throw_file_error(path, "holds a " + std::to_string(array.shape.size()) +
                               "-D array; expected one value or one row of values per sample");
  NumericTable t;
  t.rows = array.shape.empty() ? 1 : array.shape[0];
  t.columns = array.shape.size() == 2 ? array.shape[1] : 1;
  t.values = npy_as_doubles(array);
  return t;
}

}  // namespace

NumericTable read_numeric_table(const fs::path& path, const std::string& key) {
  const std::string extension = lower_extension(path);
  if (extension == ".npy") {
    if (!key.empty())
      throw_file_error(path, "a .npy file holds one array, so key '" + key + "' does not apply");
    return table_of(read_npy(path), path);
  }
  if (extension == ".npz") return table_of(read_npz_array(path, key), path);
  if (!key.empty())
    throw_file_error(path, "key '" + key + "' applies to .npz members only for tables");
  NumericTable t;
  if (extension == ".csv") {
    const CsvCells csv = parse_csv(path);
    t.names = csv.names;
    t.columns = csv.columns();
    t.rows = csv.rows.size();
    for (const auto& [number, cells] : csv.rows)
      for (std::size_t c = 0; c < cells.size(); ++c)
        t.values.push_back(
            number_or_throw(path, cells[c],
                            "line " + std::to_string(number) + ", " +
                                (csv.names.empty() ? "column " + std::to_string(c)
                                                   : "column '" + csv.names[c] + "'")));
    return t;
  }
  if (extension == ".txt" || extension.empty()) {
    const std::string text = read_file(path);
    const TextCells rows = parse_text(path, text);
    t.columns = rows.empty() ? 0 : rows[0].second.size();
    t.rows = rows.size();
    for (const auto& [number, cells] : rows)
      for (std::size_t c = 0; c < cells.size(); ++c)
        t.values.push_back(number_or_throw(
            path, cells[c], "line " + std::to_string(number) + ", column " + std::to_string(c)));
    return t;
  }
  throw_file_error(path, "unsupported file type '" + path.extension().string() + "' (expected " +
                             kFormats + ")");
}

std::vector<double> read_numeric_values(const fs::path& path, const std::string& key) {
  const std::string extension = lower_extension(path);
  if (extension == ".npy") {
    if (!key.empty())
      throw_file_error(path, "a .npy file holds one array, so key '" + key +
                                 "' does not apply (keys choose in .npz, .csv and .txt files)");
    return npy_as_doubles(read_npy(path));
  }
  if (extension == ".npz") return npy_as_doubles(read_npz_array(path, key));
  if (extension == ".csv") return read_csv(path, key);
  if (extension == ".txt" || extension.empty()) return read_text_columns(path, key);
  throw_file_error(path, "unsupported file type '" + path.extension().string() + "' (expected " +
                             kFormats + ")");
}

}  // namespace graspscope
