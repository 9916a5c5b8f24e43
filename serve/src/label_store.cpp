#include "graspscope/serve/label_store.hpp"

#include <sqlite3.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "graspscope/core/error.hpp"

namespace graspscope::serve {
namespace fs = std::filesystem;
namespace {

constexpr int kApplicationId = 0x47534c42;  // "GSLB": a graspscope label store
constexpr int kBusyMilliseconds = 5000;
constexpr std::size_t kMaxNote = 2000, kMaxTags = 20, kMaxTag = 64;

constexpr char kSchema[] = R"sql(
CREATE TABLE events(
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  time REAL NOT NULL,
  user TEXT NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('label', 'undo')),
  target_kind TEXT NOT NULL,
  source TEXT NOT NULL,
  source_hash TEXT NOT NULL,
  part INTEGER NOT NULL,
  item INTEGER NOT NULL,
  value TEXT,
  note TEXT NOT NULL DEFAULT '',
  tags TEXT NOT NULL DEFAULT '[]',
  undoes INTEGER REFERENCES events(id));
CREATE INDEX events_by_target ON events(source, target_kind, part, item, user, id);
)sql";

double now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

struct LabelStore::Db {
  sqlite3* db = nullptr;
  fs::path path;
  ~Db() {
    if (db) sqlite3_close_v2(db);
  }

  // Error (bad input: the file is not a store) or RunError (the store cannot be written), naming
  // the file and SQLite's reason.
  [[noreturn]] void fail(const std::string& doing, int code) const {
    const std::string why = db ? sqlite3_errmsg(db) : sqlite3_errstr(code);
    const int primary = code & 0xff;
    if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT)
      throw_file_error(path, "is not a graspscope label store (" + why + ")");
    std::string message = path.string() + ": " + doing + ": " + why;
    if (primary == SQLITE_FULL) message += " (the disk is full)";
    if (primary == SQLITE_IOERR) message += " (is the disk full or failing?)";
    if (primary == SQLITE_READONLY) message += " (the store or its folder is read-only)";
    if (primary == SQLITE_BUSY) message += " (another process held the store for 5 s)";
    throw RunError(message);
  }

  void exec(const char* sql, const std::string& doing) {
    char* error = nullptr;
    const int code = sqlite3_exec(db, sql, nullptr, nullptr, &error);
    sqlite3_free(error);
    if (code != SQLITE_OK) fail(doing, code);
  }

  std::int64_t pragma_int(const char* sql) {
    sqlite3_stmt* s = nullptr;
    int code = sqlite3_prepare_v2(db, sql, -1, &s, nullptr);
    std::int64_t v = 0;
    if (code == SQLITE_OK && (code = sqlite3_step(s)) == SQLITE_ROW) v = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    if (code != SQLITE_ROW && code != SQLITE_OK && code != SQLITE_DONE) fail("reading it", code);
    return v;
  }
};

// A prepared statement, reset and finalized when it goes: a stepped statement left unreset keeps
// a read snapshot open and the WAL grows without bound.
class Statement {
 public:
  Statement(LabelStore::Db& db, const char* sql) : db_(db) {
    if (const int code = sqlite3_prepare_v2(db.db, sql, -1, &s_, nullptr); code != SQLITE_OK)
      db.fail("preparing a statement", code);
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement& text(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& integer(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Statement& real(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Statement& null(int i) {
    sqlite3_bind_null(s_, i);
    return *this;
  }
  // True while there is a row; throws on an error.
  bool step(const std::string& doing) {
    const int code = sqlite3_step(s_);
    if (code == SQLITE_ROW) return true;
    if (code != SQLITE_DONE) db_.fail(doing, code);
    return false;
  }
  std::string column_text(int i) const {
    const auto* p = sqlite3_column_text(s_, i);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  std::int64_t column_int(int i) const { return sqlite3_column_int64(s_, i); }
  double column_real(int i) const { return sqlite3_column_double(s_, i); }
  sqlite3_stmt* get() { return s_; }

 private:
  LabelStore::Db& db_;
  sqlite3_stmt* s_ = nullptr;
};

void check_label(const std::string& value, const std::string& user, const std::string& note,
                 const std::vector<std::string>& tags) {
  bool is_class =
      !value.empty() && value.size() <= 2 &&
      std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (is_class && (std::stoi(value) > 63 || (value.size() == 2 && value[0] == '0')))
    is_class = false;
  if (!is_class && value != "good" && value != "bad" && value != "unsure")
    throw Error("label '" + value.substr(0, 40) +
                "': expected a class 0 .. 63, good, bad or unsure");
  if (user.empty() || user.size() > 64 || !std::all_of(user.begin(), user.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
               c == '@';
      }))
    throw Error("user '" + user.substr(0, 64) +
                "': expected 1 to 64 letters, digits, '_', '-', '.' or '@'");
  if (note.size() > kMaxNote)
    throw Error("note: longer than " + std::to_string(kMaxNote) + " bytes");
  const auto control = [](const std::string& text) {
    return std::any_of(text.begin(), text.end(),
                       [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
  };
  if (control(note)) throw Error("note: holds a line break or another control character");
  if (tags.size() > kMaxTags) throw Error("tags: more than " + std::to_string(kMaxTags));
  for (const std::string& t : tags)
    if (t.empty() || t.size() > kMaxTag || control(t) || t.find(';') != std::string::npos)
      throw Error("tag '" + t.substr(0, kMaxTag) + "': expected 1 to " + std::to_string(kMaxTag) +
                  " characters, no ';' and no control characters");
}

std::unique_ptr<LabelStore> LabelStore::open(const fs::path& path) {
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (exists && !fs::is_regular_file(path, ec)) throw_file_error(path, "is not a regular file");
  if (exists && fs::file_size(path, ec) > 0) {
    // Checked before SQLite opens it, so that no other file is ever touched.
    char header[16] = {};
    std::ifstream in(path, std::ios::binary);
    in.read(header, sizeof header);
    if (!in || std::string(header, 16) != std::string("SQLite format 3\0", 16))
      throw_file_error(path, "is not a graspscope label store (not a SQLite database)");
  }
  auto db = std::make_unique<Db>();
  db->path = path;
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX;
  if (const int code = sqlite3_open_v2(path.c_str(), &db->db, flags, nullptr); code != SQLITE_OK)
    db->fail("opening it", code);
  sqlite3_busy_timeout(db->db, kBusyMilliseconds);
  sqlite3_extended_result_codes(db->db, 1);
  const std::int64_t application = db->pragma_int("PRAGMA application_id");
  const std::int64_t tables =
      db->pragma_int("SELECT count(*) FROM sqlite_schema WHERE type = 'table'");
  if (application == 0 && tables == 0) {
    db->exec("BEGIN IMMEDIATE", "creating the store");
    db->exec(kSchema, "creating the store");
    db->exec(("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str(),
             "creating the store");
    db->exec(("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str(),
             "creating the store");
    db->exec("COMMIT", "creating the store");
  } else if (application != kApplicationId) {
    throw_file_error(path, "is another program's SQLite database, not a graspscope label store");
  }
  const std::int64_t version = db->pragma_int("PRAGMA user_version");
  if (version > kSchemaVersion)
    throw_file_error(path, "was made by a newer graspscope (label store schema " +
                               std::to_string(version) + "; this one reads up to " +
                               std::to_string(kSchemaVersion) + ")");
  // Schema 1 is the first; an older store would be migrated here, in one transaction.
  {
    Statement check(*db, "PRAGMA quick_check");
    std::string verdict = check.step("checking it") ? check.column_text(0) : "";
    if (verdict != "ok") {
      // One line of SQLite's report: the first finding under its "*** in database main ***".
      if (verdict.rfind("***", 0) == 0) verdict.erase(0, verdict.find('\n') + 1);
      verdict = verdict.substr(0, verdict.find('\n'));
      throw_file_error(path, "is damaged (SQLite's check: " + verdict + ")");
    }
  }
  db->exec("PRAGMA journal_mode = WAL", "switching it to WAL mode");
  db->exec("PRAGMA synchronous = NORMAL", "setting its synchronous mode");
  return std::unique_ptr<LabelStore>(new LabelStore(path, std::move(db)));
}

LabelStore::LabelStore(fs::path path, std::unique_ptr<Db> db)
    : path_(std::move(path)), db_(std::move(db)) {}

LabelStore::~LabelStore() = default;

namespace {

constexpr char kInsert[] =
    "INSERT INTO events(time, user, kind, target_kind, source, source_hash, part, item, value, "
    "note, tags, undoes) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)";

void bind_target(Statement& s, const LabelTarget& t, int first) {
  s.text(first, t.kind).text(first + 1, t.source).text(first + 2, t.source_hash);
  s.integer(first + 3, t.part).integer(first + 4, t.item);
}

}  // namespace

std::int64_t LabelStore::add(const LabelTarget& target, const std::string& user,
                             const std::string& value, const std::string& note,
                             const std::vector<std::string>& tags) {
  check_label(value, user, note, tags);
  std::lock_guard lock(mutex_);
  Statement insert(*db_, kInsert);
  insert.real(1, now()).text(2, user).text(3, "label");
  bind_target(insert, target, 4);
  insert.text(9, value).text(10, note).text(11, nlohmann::json(tags).dump()).null(12);
  insert.step("saving a label");
  return sqlite3_last_insert_rowid(db_->db);
}

void LabelStore::add_all(const std::vector<Addition>& additions) {
  for (const Addition& a : additions) check_label(a.value, a.user, a.note, a.tags);
  std::lock_guard lock(mutex_);
  db_->exec("BEGIN IMMEDIATE", "saving labels");
  try {
    Statement insert(*db_, kInsert);
    const double time = now();
    for (const Addition& a : additions) {
      sqlite3_reset(insert.get());
      insert.real(1, time).text(2, a.user).text(3, "label");
      bind_target(insert, a.target, 4);
      insert.text(9, a.value).text(10, a.note).text(11, nlohmann::json(a.tags).dump()).null(12);
      insert.step("saving labels");
    }
    db_->exec("COMMIT", "saving labels");
  } catch (...) {
    sqlite3_exec(db_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::optional<std::int64_t> LabelStore::undo(const LabelTarget& target, const std::string& user) {
  check_label("unsure", user, "", {});
  std::lock_guard lock(mutex_);
  db_->exec("BEGIN IMMEDIATE", "undoing a label");
  try {
    Statement latest(*db_,
                     "SELECT id FROM events e WHERE target_kind = ?1 AND source = ?2 AND "
                     "source_hash = ?3 AND part = ?4 AND item = ?5 AND user = ?6 AND kind = "
                     "'label' AND NOT EXISTS (SELECT 1 FROM events u WHERE u.kind = 'undo' AND "
                     "u.undoes = e.id) ORDER BY id DESC LIMIT 1");
    bind_target(latest, target, 1);
    latest.text(6, user);
    if (!latest.step("finding the label to undo")) {
      db_->exec("ROLLBACK", "undoing a label");
      return std::nullopt;
    }
    const std::int64_t undone = latest.column_int(0);
    Statement insert(*db_, kInsert);
    insert.real(1, now()).text(2, user).text(3, "undo");
    bind_target(insert, target, 4);
    insert.null(9).text(10, "").text(11, "[]").integer(12, undone);
    insert.step("saving an undo");
    const std::int64_t id = sqlite3_last_insert_rowid(db_->db);
    db_->exec("COMMIT", "saving an undo");
    return id;
  } catch (...) {
    sqlite3_exec(db_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

namespace {

constexpr char kSelect[] =
    "SELECT id, time, user, kind, target_kind, source, source_hash, part, item, value, note, "
    "tags, undoes FROM events ";

// The current labels among the events a statement selects (ordered by id): per (target, user),
// the label events not undone; the last one is current.
std::vector<CurrentLabel> fold_events(Statement& events) {
  std::map<std::pair<LabelTarget, std::string>, std::vector<CurrentLabel>> stacks;
  while (events.step("reading the labels")) {
    LabelTarget t{events.column_text(4), events.column_text(5), events.column_text(6),
                  events.column_int(7), events.column_int(8)};
    auto& stack = stacks[{t, events.column_text(2)}];
    if (events.column_text(3) == "undo") {
      const std::int64_t undone = events.column_int(12);
      std::erase_if(stack, [&](const CurrentLabel& l) { return l.event == undone; });
      continue;
    }
    CurrentLabel l;
    l.target = t;
    l.user = events.column_text(2);
    l.value = events.column_text(9);
    l.note = events.column_text(10);
    const nlohmann::json tags = nlohmann::json::parse(events.column_text(11), nullptr, false);
    if (tags.is_array())
      for (const auto& tag : tags)
        if (tag.is_string()) l.tags.push_back(tag.get<std::string>());
    l.time = events.column_real(1);
    l.event = events.column_int(0);
    stack.push_back(std::move(l));
  }
  std::vector<CurrentLabel> out;
  for (auto& [key, stack] : stacks)
    if (!stack.empty()) out.push_back(std::move(stack.back()));
  return out;
}

}  // namespace

std::vector<CurrentLabel> LabelStore::current(const std::optional<std::string>& source) {
  std::lock_guard lock(mutex_);
  Statement events(
      *db_, (std::string(kSelect) + (source ? "WHERE source = ?1 " : "") + "ORDER BY id").c_str());
  if (source) events.text(1, *source);
  return fold_events(events);
}

std::vector<CurrentLabel> LabelStore::current_of(const LabelTarget& target) {
  std::lock_guard lock(mutex_);
  Statement events(*db_, (std::string(kSelect) +
                          "WHERE target_kind = ?1 AND source = ?2 AND source_hash = ?3 AND part "
                          "= ?4 AND item = ?5 ORDER BY id")
                             .c_str());
  bind_target(events, target, 1);
  return fold_events(events);
}

std::size_t LabelStore::events() {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(db_->pragma_int("SELECT count(*) FROM events"));
}

}  // namespace graspscope::serve
