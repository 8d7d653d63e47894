#pragma once
// A sweep's results: one SQLite file in WAL mode (a kill -9 at any moment leaves it whole; a
// transaction is on disk once committed, and an interrupted one is rolled back on next open).
//
//   results(hash TEXT PRIMARY KEY, params TEXT, result TEXT, status TEXT, error TEXT,
//           started TEXT, finished TEXT, seconds REAL, host TEXT, version TEXT, timing TEXT)
//   meta(key TEXT PRIMARY KEY, value TEXT)
//
// params: the state point's canonical JSON {"options": {...}, "solver": ...}; result: the
// solver's --json object without the keys that describe the run rather than the point
// (timing, peak_memory_mb, provenance, threads_used; timing and threads_used are kept in the
// timing column, the provenance in meta); status: done | failed (error: the solver's message).
#include <sqlite3.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

namespace restitution::sweep {

struct Row {
  std::string hash, params, result, status, error, started, finished;
  double seconds = 0;
  std::string host, version, timing;
};

class Store {
 public:
  // Opens (creating it and its tables unless read_only); InputError naming `field` (the
  // option that named the file) when it cannot, when it is not a regular file (read_only: or
  // absent), read-only though written, or not a results store (another program's database,
  // a results table without every column). Every later SQLite error is an InputError naming
  // `field` as well: it comes from the file (a full disk, a damaged or hostile file).
  explicit Store(const std::string& path, bool read_only = false,
                 const std::string& field = "--store");
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& path() const { return path_; }
  const std::string& field() const { return field_; }  // the option that named it
  // An exclusive flock on the file, held until the store is closed: a second sweep writing the
  // same store is refused (InputError: "... is in use by another sweep (pid N)"); readers are
  // not affected.
  void lock();
  // hash -> status of every row.
  std::unordered_map<std::string, std::string> statuses() const;
  // One transaction. A done row is never replaced; a failed one is replaced by its rerun.
  void insert(const std::vector<Row>& rows);
  // Every row in hash order; `status` empty: all.
  void for_each(const std::function<void(const Row&)>& visit, const std::string& status = "") const;
  std::size_t count(const std::string& status = "") const;

  void set_meta(const std::string& key, const std::string& value);
  std::optional<std::string> meta(const std::string& key) const;
  // The rows of another store (INSERT with the same rule as insert()), in one transaction;
  // returns how many of its rows were new here or replaced a failure. `field` names it in errors.
  std::size_t merge_from(const std::string& other_path, const std::string& field = "parts");
  // PRAGMA integrity_check: "ok" when the file is sound.
  std::string integrity() const;

 private:
  std::string path_, field_;
  sqlite3* db_ = nullptr;
  int lock_fd_ = -1;  // lock()'s descriptor, closed after the database
  void exec(const std::string& sql) const;
  void check_schema(const std::set<std::string>& tables) const;
  [[noreturn]] void fail(const std::string& what) const;
};

}  // namespace restitution::sweep
