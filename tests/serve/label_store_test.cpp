// The label store: latest label per user and target, undo as an event, the whole history kept,
// two writers on one file, and every file that is not a store refused with the file untouched.
#include "graspscope/serve/label_store.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::serve {
namespace {

using testing::quoted;

const LabelTarget kDatapoint{"datapoint", "/data/set", "", 3, 17};
const LabelTarget kGrasp{"grasp", "/runs/demo", "abc", 0, 335};

std::string value_of(LabelStore& store, const LabelTarget& t, const std::string& user) {
  for (const CurrentLabel& l : store.current_of(t))
    if (l.user == user) return l.value;
  return "";
}

TEST(LabelStore, TheLatestLabelOfAUserWinsAndUndoFallsBack) {
  testing::ScratchDir dir;
  auto store = LabelStore::open(dir / "labels.sqlite");
  store->add(kDatapoint, "ana", "1", "", {});
  store->add(kDatapoint, "ana", "4", "sharp edge", {"edge", "recheck"});
  store->add(kDatapoint, "ben", "bad", "", {});
  store->add(kGrasp, "ana", "good", "", {});
  EXPECT_EQ(value_of(*store, kDatapoint, "ana"), "4");
  EXPECT_EQ(value_of(*store, kDatapoint, "ben"), "bad");
  const auto labels = store->current_of(kDatapoint);
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0].note, "sharp edge");
  EXPECT_EQ(labels[0].tags, (std::vector<std::string>{"edge", "recheck"}));
  ASSERT_TRUE(store->undo(kDatapoint, "ana"));
  EXPECT_EQ(value_of(*store, kDatapoint, "ana"), "1");
  ASSERT_TRUE(store->undo(kDatapoint, "ana"));
  EXPECT_EQ(value_of(*store, kDatapoint, "ana"), "");
  EXPECT_FALSE(store->undo(kDatapoint, "ana"));  // nothing left to undo
  EXPECT_EQ(value_of(*store, kDatapoint, "ben"), "bad");
  EXPECT_EQ(store->current().size(), 2u);  // ben's datapoint and ana's grasp
  EXPECT_EQ(store->current("/runs/demo").size(), 1u);
  EXPECT_EQ(store->events(), 6u);  // four labels and two undos: the history stays
  store.reset();
  auto again = LabelStore::open(dir / "labels.sqlite");  // and survives closing
  EXPECT_EQ(value_of(*again, kGrasp, "ana"), "good");
  EXPECT_EQ(again->events(), 6u);
}

TEST(LabelStore, RefusesBadValuesUsersNotesAndTags) {
  testing::ScratchDir dir;
  auto store = LabelStore::open(dir / "labels.sqlite");
  for (const std::string value : {"64", "-1", "07", "great", "", "1.5"})
    EXPECT_THROW(store->add(kDatapoint, "ana", value, "", {}), Error) << value;
  EXPECT_THROW(store->add(kDatapoint, "two words", "1", "", {}), Error);
  EXPECT_THROW(store->add(kDatapoint, "ana", "1", "line\nbreak", {}), Error);
  EXPECT_THROW(store->add(kDatapoint, "ana", "1", "\x1b[31mred", {}), Error);
  EXPECT_THROW(store->add(kDatapoint, "ana", "1", "", {"a;b"}), Error);
  EXPECT_EQ(store->events(), 0u);
}

TEST(LabelStore, TwoWritersOnOneFileLoseNothing) {
  testing::ScratchDir dir;
  LabelStore::open(dir / "labels.sqlite");  // created
  std::vector<std::thread> writers;
  for (int w = 0; w < 2; ++w)
    writers.emplace_back([&, w] {
      auto store = LabelStore::open(dir / "labels.sqlite");  // a connection of its own
      for (int i = 0; i < 300; ++i)
        store->add({"datapoint", "/d", "", w, i}, "user" + std::to_string(w), std::to_string(i % 6),
                   "", {});
    });
  for (auto& t : writers) t.join();
  auto store = LabelStore::open(dir / "labels.sqlite");
  EXPECT_EQ(store->events(), 600u);
  EXPECT_EQ(store->current().size(), 600u);
  const auto check = testing::run_python(
      "import sqlite3, sys\nc = sqlite3.connect(sys.argv[1])\n"
      "print(c.execute('PRAGMA integrity_check').fetchone()[0], "
      "c.execute('SELECT count(*) FROM events').fetchone()[0])\n",
      quoted(dir / "labels.sqlite"));
  EXPECT_EQ(check.out, "ok 600\n") << check.err;
}

TEST(LabelStore, AFileThatIsNoStoreIsRefusedAndLeftAsItWas) {
  testing::ScratchDir dir;
  {
    auto store = LabelStore::open(dir / "good.sqlite");
    for (int i = 0; i < 2000; ++i) store->add({"datapoint", "/d", "", 0, i}, "ana", "1", "", {});
  }
  std::string bytes = testing::read_text(dir / "good.sqlite");
  ASSERT_GT(bytes.size(), 8192u);
  testing::write_text(dir / "truncated.sqlite", bytes.substr(0, bytes.size() / 3));
  testing::write_text(dir / "random.sqlite", std::string(5000, '\x5a'));
  std::string damaged = bytes;
  for (std::size_t i = 4096; i < damaged.size(); i += 7) damaged[i] = static_cast<char>(i * 31);
  testing::write_text(dir / "damaged.sqlite", damaged);
  const auto made = testing::run_python(
      "import sqlite3, sys\n"
      "c = sqlite3.connect(sys.argv[1]); c.execute('CREATE TABLE t(x)'); c.commit()\n"
      "c = sqlite3.connect(sys.argv[2]); c.execute('CREATE TABLE t(x)');"
      " c.execute('PRAGMA application_id = 1196641346'); c.execute('PRAGMA user_version = 99');"
      " c.commit()\n",
      quoted(dir / "other.sqlite") + " " + quoted(dir / "newer.sqlite"));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"truncated.sqlite", ""},  // SQLite's words differ: malformed, or no store
      {"random.sqlite", "not a SQLite database"},
      {"damaged.sqlite", ""},
      {"other.sqlite", "another program's"},
      {"newer.sqlite", "newer graspscope"}};
  for (const auto& [name, says] : cases) {
    const std::string before = testing::read_text(dir / name);
    testing::expect_file_error([&] { LabelStore::open(dir / name); }, dir / name, says);
    EXPECT_EQ(testing::read_text(dir / name), before) << name << " was changed";
    EXPECT_FALSE(std::filesystem::exists(dir / (name + "-wal"))) << name;
  }
  EXPECT_THROW(LabelStore::open(dir / "no/such/folder/labels.sqlite"), RunError);
}

}  // namespace
}  // namespace graspscope::serve
