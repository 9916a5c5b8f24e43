// The labelling store: one SQLite file (WAL mode) of append-only label events, each with its
// time, user, target, value, note and tags. Nothing is ever changed or deleted: the latest label
// of a user on a target wins, an undo is an event of its own, and the whole history stays. A
// label is acknowledged only once its transaction has committed, so an acknowledged label
// survives the process being killed at any moment; two processes on one store take turns through
// SQLite's locks (a busy timeout of 5 s).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "graspscope/serve/export.hpp"

namespace graspscope::serve {

// What a label is about. A datapoint of a Dex-Net dataset: its folder, the hash of its
// config.json (empty without one), its shard and row. A grasp of a session: its folder, the hash
// of its results.json, the run of the CEM (0 the session's scorer, 1 the compared one) and the
// grasp's id.
struct GRASPSCOPE_SERVE_API LabelTarget {
  std::string kind;    // "datapoint" or "grasp"
  std::string source;  // absolute folder
  std::string source_hash;
  std::int64_t part = 0;  // shard number, or CEM run
  std::int64_t item = 0;  // row in the shard, or grasp id
  friend bool operator==(const LabelTarget&, const LabelTarget&) = default;
  friend auto operator<=>(const LabelTarget&, const LabelTarget&) = default;
};

// The current label of one user on one target.
struct GRASPSCOPE_SERVE_API CurrentLabel {
  LabelTarget target;
  std::string user;
  std::string value;  // a class "0" .. "63", or "good", "bad", "unsure"
  std::string note;
  std::vector<std::string> tags;
  double time = 0;  // seconds since the epoch
  std::int64_t event = 0;
};

// Error naming what is wrong with a label's value, user, note or tags.
GRASPSCOPE_SERVE_API void check_label(const std::string& value, const std::string& user,
                                      const std::string& note,
                                      const std::vector<std::string>& tags);

class GRASPSCOPE_SERVE_API LabelStore {
 public:
  static constexpr int kSchemaVersion = 1;

  // Opens the store, creating it when the file does not exist or is empty. Error naming the file
  // when it is not a SQLite database, is damaged, is another program's, or was made by a newer
  // graspscope (its schema version above kSchemaVersion); an older schema is migrated. The file
  // is left as it was on every error. RunError naming it when it cannot be created.
  static std::unique_ptr<LabelStore> open(const std::filesystem::path& path);
  ~LabelStore();

  // Appends one label event and commits it; returns its id. RunError naming the store when the
  // commit fails (disk full, read-only, locked past the busy timeout): nothing was saved then.
  std::int64_t add(const LabelTarget& target, const std::string& user, const std::string& value,
                   const std::string& note, const std::vector<std::string>& tags);
  // Many labels in one transaction, all checked first: all are saved, or (an Error or RunError)
  // none.
  struct Addition {
    LabelTarget target;
    std::string user, value, note;
    std::vector<std::string> tags;
  };
  void add_all(const std::vector<Addition>& additions);
  // Undoes the user's latest label on the target that is not undone yet, as an event; returns
  // its id, or nothing when there is no label to undo.
  std::optional<std::int64_t> undo(const LabelTarget& target, const std::string& user);
  // The current labels (latest per user and target, undone ones dropped), of one source folder
  // or of all; by target, then user.
  std::vector<CurrentLabel> current(const std::optional<std::string>& source = std::nullopt);
  // The current labels of one target, by user.
  std::vector<CurrentLabel> current_of(const LabelTarget& target);
  // Every event ever written.
  std::size_t events();
  const std::filesystem::path& path() const { return path_; }

  struct Db;  // the SQLite connection, opaque

 private:
  LabelStore(std::filesystem::path path, std::unique_ptr<Db> db);
  std::filesystem::path path_;
  std::unique_ptr<Db> db_;
  std::mutex mutex_;
};

}  // namespace graspscope::serve
