// A column of numbers from the files users make with numpy or spreadsheets (.npy, .npz, .csv,
// whitespace-separated .txt), behind one call: grasp metrics, labels, predictions.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graspscope/core/export.hpp"

namespace graspscope {

// The numbers in path, chosen by key, by the file's extension (case-insensitive):
// - .npy: every value of the array, flattened in C order (any dtype read_npy reads); key must be
//   empty.
// - .npz: the member named key ("q" or "q.npy"), flattened; an empty key takes the only member.
// - .csv: comma-separated, one row a line. The first line is a header unless all its cells are
//   numbers; with no header, a '#' comment line just above the first row that has as many cells
//   is taken as one (np.savetxt(..., header="a,b") writes "# a,b"). key names a column of the
//   header or gives its 0-based index; empty takes the only column. Cells may be quoted
//   ("0.5") and padded with spaces; other '#' lines and empty lines are skipped.
// - .txt or no extension: whitespace-separated columns, '#' starts a comment (np.savetxt's
//   default); key is a 0-based column index, empty takes the only column.
// Only the chosen column must hold numbers; "nan", "inf" and "-inf" are numbers (callers count
// non-finite values). The result may be empty (an empty array, a header-only CSV).
// Error ("PATH: why", naming the line and cell where there is one) for a missing or unreadable
// file, an unknown extension, a key that matches nothing (the message lists the choices), rows of
// unequal length and a cell that is not a number.
GRASPSCOPE_CORE_API std::vector<double> read_numeric_values(const std::filesystem::path& path,
                                                            const std::string& key = "");

// Every column at once, for per-sample rows (class probabilities, logits): a .npy or .npz member
// (key) vector is one column, N x K is K columns; a .csv or .txt file's columns (names from its
// header, if any). Values row-major. The same errors as above, and for arrays of more than two
// dimensions.
struct NumericTable {
  std::size_t rows = 0, columns = 0;
  std::vector<double> values;      // rows x columns, row-major
  std::vector<std::string> names;  // a CSV header's, else empty
  double at(std::size_t row, std::size_t column) const { return values[row * columns + column]; }
};
GRASPSCOPE_CORE_API NumericTable read_numeric_table(const std::filesystem::path& path,
                                                    const std::string& key = "");

}  // namespace graspscope
