#include "graspscope/core/numeric_file.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "graspscope/core/error.hpp"
#include "graspscope/core/npy.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::expect_file_error;
using testing::ScratchDir;
using testing::shell_quote;
using testing::write_text;

// Equal values, bit for bit (NaN equals NaN, -0.0 differs from 0.0).
void expect_same(const std::vector<double>& got, const std::vector<double>& want,
                 const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  std::size_t mismatches = 0;
  std::string first;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const bool same = std::isnan(want[i]) ? std::isnan(got[i])
                                          : std::bit_cast<std::uint64_t>(got[i]) ==
                                                std::bit_cast<std::uint64_t>(want[i]);
    if (!same && mismatches++ == 0) {
      std::ostringstream text;
      text << "[" << i << "] " << got[i] << " != " << want[i];
      first = text.str();
    }
  }
  EXPECT_EQ(mismatches, 0u) << what << ", first " << first;
}

std::vector<double> expected(const ScratchDir& dir, const std::string& name) {
  return npy_as_doubles(read_npy(dir / ("expected_" + name + ".npy")));
}

// numpy writes each file and, as expected_NAME.npy, the float64 values a reader should get.
constexpr char kWriteFiles[] = R"(
import sys, numpy as np
d = sys.argv[1]
rng = np.random.default_rng(11)
def expect(name, values):
    np.save(f"{d}/expected_{name}.npy", np.ascontiguousarray(values, dtype="<f8").ravel())

q = rng.random(50)
q[[3, 17, 41]] = [np.nan, np.inf, -np.inf]
q[5] = 5e-324  # a subnormal survives the text round trip
labels = rng.integers(0, 5, size=50)
table = np.column_stack([np.arange(50), q, labels])

# .npy: any dtype, flattened in C order.
m = np.asfortranarray(rng.standard_normal((4, 5)).astype(">f4"))
np.save(f"{d}/matrix.npy", m); expect("matrix", m)
np.save(f"{d}/flags.npy", q > 0.5); expect("flags", q > 0.5)
np.save(f"{d}/half.npy", q.astype(np.float16)); expect("half", q.astype(np.float16))
np.save(f"{d}/ids.npy", labels.astype(np.uint8)); expect("ids", labels)

# .npz: by member name; a single member needs no key.
np.savez(f"{d}/metrics.npz", quality=q, labels=labels.astype(">i8"))
np.savez_compressed(f"{d}/single.npz", q.astype(np.float32)); expect("single", q.astype(np.float32))
expect("q", q); expect("labels", labels)

# .csv: a plain header, numpy's "# " header, no header, one column.
np.savetxt(f"{d}/table.csv", table, delimiter=",", header="grasp,quality,label", comments="")
np.savetxt(f"{d}/commented.csv", table, delimiter=", ", header="grasp,quality,label", fmt="%.17g")
np.savetxt(f"{d}/bare.csv", table, delimiter=",")
np.savetxt(f"{d}/column.csv", q)
np.savetxt(f"{d}/Upper.CSV", q)

# .txt and no extension: whitespace-separated, '#' comments.
np.savetxt(f"{d}/column.txt", q)
np.savetxt(f"{d}/table.txt", table, header="grasp quality label\nwritten by numpy", fmt="%.17g")
np.savetxt(f"{d}/noext", table, delimiter="\t")
print("ok")
)";

TEST(NumericFile, ReadsWhatNumpyWrites) {
  ScratchDir dir;
  const auto result = testing::run_python(kWriteFiles, shell_quote(dir.path().string()));
  ASSERT_EQ(result.out, "ok\n") << result.err;
  const std::vector<double> q = expected(dir, "q");
  const std::vector<double> labels = expected(dir, "labels");
  std::vector<double> grasp(50);
  for (std::size_t i = 0; i < grasp.size(); ++i) grasp[i] = static_cast<double>(i);

  for (const std::string name : {"matrix", "flags", "half", "ids"}) {
    expect_same(read_numeric_values(dir / (name + ".npy")), expected(dir, name), name + ".npy");
  }
  expect_same(read_numeric_values(dir / "metrics.npz", "quality"), q, "npz quality");
  expect_same(read_numeric_values(dir / "metrics.npz", "quality.npy"), q, "npz quality.npy");
  expect_same(read_numeric_values(dir / "metrics.npz", "labels"), labels, "npz labels");
  expect_same(read_numeric_values(dir / "single.npz"), expected(dir, "single"), "single npz");

  for (const std::string name : {"table.csv", "commented.csv"}) {
    expect_same(read_numeric_values(dir / name, "quality"), q, name + " quality");
    expect_same(read_numeric_values(dir / name, "label"), labels, name + " label");
    expect_same(read_numeric_values(dir / name, "0"), grasp, name + " column 0");
  }
  expect_same(read_numeric_values(dir / "bare.csv", "1"), q, "bare.csv 1");
  expect_same(read_numeric_values(dir / "bare.csv", "2"), labels, "bare.csv 2");
  expect_same(read_numeric_values(dir / "column.csv"), q, "column.csv");
  expect_same(read_numeric_values(dir / "Upper.CSV"), q, "Upper.CSV");

  expect_same(read_numeric_values(dir / "column.txt"), q, "column.txt");
  expect_same(read_numeric_values(dir / "table.txt", "1"), q, "table.txt 1");
  expect_same(read_numeric_values(dir / "table.txt", "2"), labels, "table.txt 2");
  expect_same(read_numeric_values(dir / "noext", "1"), q, "noext 1");
}

TEST(NumericFile, ReadsSpreadsheetCsv) {
  ScratchDir dir;
  // A byte order mark, CRLF line ends, quoted names, padding, empty lines, a text column, '+'.
  write_text(dir / "sheet.csv",
             "\xEF\xBB\xBF\"object, name\" , \"q\"\r\n"
             "\r\n"
             "\"mug, blue\", 0.5\r\n"
             "bowl,  +1.25 \r\n"
             "   \r\n"
             "plate,NaN\r\n"
             "cup,\"-inf\"\r\n"
             "fork,1e-3");
  const std::vector<double> q = read_numeric_values(dir / "sheet.csv", "q");
  ASSERT_EQ(q.size(), 5u);
  EXPECT_EQ(q[0], 0.5);
  EXPECT_EQ(q[1], 1.25);
  EXPECT_TRUE(std::isnan(q[2]));
  EXPECT_EQ(q[3], -INFINITY);
  EXPECT_EQ(q[4], 1e-3);
  EXPECT_EQ(read_numeric_values(dir / "sheet.csv", "1").size(), 5u);
  // A header alone is an empty column.
  write_text(dir / "header_only.csv", "quality\n");
  EXPECT_TRUE(read_numeric_values(dir / "header_only.csv").empty());
  write_text(dir / "commented.txt", "# quality\n1 # first\n\n  2\t\n#3\n4e0\n");
  EXPECT_EQ(read_numeric_values(dir / "commented.txt"), (std::vector<double>{1, 2, 4}));
}

TEST(NumericFile, BadFilesAreErrorsNamingTheFileAndTheReason) {
  ScratchDir dir;
  const auto result = testing::run_python(R"(
import sys, numpy as np
d = sys.argv[1]
np.savez(d + "/two.npz", quality=np.zeros(3), labels=np.ones(3))
np.savez(d + "/nothing.npz")
np.save(d + "/complex.npy", np.array([1j]))
np.save(d + "/q.npy", np.zeros(3))
)",
                                          shell_quote(dir.path().string()));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto expect_error = [&](const std::string& name, const std::string& key,
                          const std::string& reason) {
    SCOPED_TRACE(name + " key '" + key + "'");
    expect_file_error([&] { read_numeric_values(dir / name, key); }, dir / name, reason);
  };

  expect_error("q.npy", "quality", "a .npy file holds one array, so key 'quality' does not apply");
  expect_error("complex.npy", "", "unsupported NPY dtype '<c16' (complex numbers)");
  expect_error("two.npz", "", "holds 2 arrays ('quality', 'labels'); choose one with a key");
  expect_error("two.npz", "grasp", "has no array 'grasp' (arrays: 'quality', 'labels')");
  expect_error("nothing.npz", "", "holds no arrays");
  write_text(dir / "text.npz", "quality\n0.5\n");
  expect_error("text.npz", "", "not a zip archive");

  write_text(dir / "table.csv", "grasp,quality,label\n0,0.5,1\n1,abc,2\n2,,3\n");
  expect_error("table.csv", "quality", "line 3, column 'quality': cell 'abc' is not a number");
  expect_error("table.csv", "", "has 3 columns ('grasp', 'quality', 'label'); choose one");
  expect_error("table.csv", "q", "has no column 'q' (columns: 'grasp', 'quality', 'label')");
  expect_error("table.csv", "7", "has no column '7'");
  write_text(dir / "empty_cell.csv", "grasp,quality\n0,0.5\n1,\n");
  expect_error("empty_cell.csv", "quality", "line 3, column 'quality': empty cell");
  write_text(dir / "ragged.csv", "a,b,c\n1,2,3\n\n4,5\n");
  expect_error("ragged.csv", "a", "line 4 has 2 cells, expected 3 like the header on line 1");
  write_text(dir / "ragged_bare.csv", "1,2\n3,4,5\n");
  expect_error("ragged_bare.csv", "0", "line 2 has 3 cells, expected 2 like line 1");
  write_text(dir / "bare.csv", "1,2\n3,4\n");
  expect_error("bare.csv", "", "has 2 columns and no header line; choose one with a 0-based");
  expect_error("bare.csv", "quality", "has no header line, so key 'quality' must be a 0-based");
  expect_error("bare.csv", "2", "column index 2 is out of range (the file has 2 columns)");
  write_text(dir / "huge.csv", "q\n1e999\n");
  expect_error("huge.csv", "", "line 2, column 'q': cell '1e999' is outside the range of a double");
  write_text(dir / "quote.csv", "q\n\"0.5\n");
  expect_error("quote.csv", "", "line 2: a quoted cell has no end quote");
  write_text(dir / "after_quote.csv", "q\n\"0.5\"x\n");
  expect_error("after_quote.csv", "", "line 2: text after a quoted cell");
  write_text(dir / "semicolon.csv", "1;2\n3;4\n");
  expect_error("semicolon.csv", "", "line 2, column '1;2': cell '3;4' is not a number");

  write_text(dir / "values.txt", "# q\n0.5\nx\n");
  expect_error("values.txt", "", "line 3, column 0: cell 'x' is not a number");
  write_text(dir / "ragged.txt", "1 2\n3\n");
  expect_error("ragged.txt", "0", "line 2 has 1 column, expected 2 like line 1");
  write_text(dir / "pairs.txt", "1 2\n3 4\n");
  expect_error("pairs.txt", "", "has 2 columns; choose one with a 0-based column index as key");
  write_text(dir / "one.txt", "1\n2\n");
  expect_error("one.txt", "quality", "key 'quality' is not a 0-based column index");
  expect_error("one.txt", "1", "column index 1 is out of range (the file has 1 column)");

  write_text(dir / "metrics.xlsx", "");
  expect_error("metrics.xlsx", "",
               "unsupported file type '.xlsx' (expected .npy, .npz, .csv, .txt or no extension)");
  expect_error("missing.csv", "", "no such file");
  expect_error("missing.npz", "", "no such file");
  expect_error("missing.npy", "", "no such file");
  expect_error("missing.txt", "", "no such file");
}

TEST(NumericFile, TablesKeepRowsAndColumns) {
  testing::ScratchDir dir;
  const auto r = testing::run_python(R"(
import sys, numpy as np
p = np.arange(12, dtype=np.float32).reshape(4, 3) / 10
np.save(sys.argv[1] + "/p.npy", p)
np.savez(sys.argv[1] + "/p.npz", probs=p, ids=np.arange(4))
np.savetxt(sys.argv[1] + "/p.csv", p, delimiter=",", header="a,b,c", comments="")
np.savetxt(sys.argv[1] + "/p.txt", p)
np.save(sys.argv[1] + "/cube.npy", np.zeros((2, 2, 2)))
)",
                                     testing::shell_quote(dir.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& [file, key] : std::vector<std::pair<std::string, std::string>>{
           {"p.npy", ""}, {"p.npz", "probs"}, {"p.csv", ""}, {"p.txt", ""}}) {
    const NumericTable t = read_numeric_table(dir / file, key);
    ASSERT_EQ(t.rows, 4u) << file;
    ASSERT_EQ(t.columns, 3u) << file;
    EXPECT_NEAR(t.at(2, 1), 0.7, 1e-6) << file;
  }
  EXPECT_EQ(read_numeric_table(dir / "p.csv").names, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(read_numeric_table(dir / "p.npz", "ids").columns, 1u);
  testing::expect_file_error([&] { read_numeric_table(dir / "cube.npy"); }, dir / "cube.npy",
                             "3-D array");
}

}  // namespace
}  // namespace graspscope
