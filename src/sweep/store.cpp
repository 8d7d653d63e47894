#include "store.hpp"

#include <stdexcept>

#include "restitution/errors.hpp"

namespace restitution::sweep {
namespace {

constexpr const char* columns =
    "hash, params, result, status, error, started, finished, seconds, host, version, timing";
// A done row stays; anything else is replaced by the newer attempt.
constexpr const char* upsert =
    " ON CONFLICT(hash) DO UPDATE SET params = excluded.params, result = excluded.result, "
    "status = excluded.status, error = excluded.error, started = excluded.started, "
    "finished = excluded.finished, seconds = excluded.seconds, host = excluded.host, "
    "version = excluded.version, timing = excluded.timing WHERE results.status <> 'done'";

// A prepared statement, finalized on every path.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("SQLite: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return s_; }
  void text(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  std::string column(int i) const {
    const unsigned char* t = sqlite3_column_text(s_, i);
    return t == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(t));
  }

 private:
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace

Store::Store(const std::string& path, bool read_only, const std::string& field) : path_(path) {
  const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(field, "cannot open " + path + ": " + message);
  }
  sqlite3_busy_timeout(db_, 60000);  // another process's commit in progress: wait for it
  try {
    if (!read_only) {
      // WAL: readers never block the writer, and a commit is one append to the log; NORMAL
      // syncs at checkpoints only, which keeps every commit across a crash of the process
      // (a power cut may lose the last ones, never the file).
      exec("PRAGMA journal_mode=WAL");
      exec("PRAGMA synchronous=NORMAL");
      exec(
          "CREATE TABLE IF NOT EXISTS results(hash TEXT PRIMARY KEY, params TEXT NOT NULL, "
          "result TEXT, status TEXT NOT NULL CHECK (status IN ('done', 'failed')), error TEXT, "
          "started TEXT, finished TEXT, seconds REAL, host TEXT, version TEXT, timing TEXT)");
      exec("CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT)");
    }
    Statement check(db_,
                    "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name "
                    "IN ('results', 'meta')");
    if (sqlite3_step(check.get()) != SQLITE_ROW || sqlite3_column_int(check.get(), 0) != 2)
      throw InputError(field, path + " is not a sweep store (no results and meta tables)");
  } catch (const std::runtime_error& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    if (dynamic_cast<const InputError*>(&e) != nullptr) throw;
    throw InputError(field, path + ": " + e.what());
  }
}

Store::~Store() {
  sqlite3_close(db_);
}

void Store::exec(const std::string& sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error != nullptr ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw std::runtime_error("SQLite: " + message + " (" + sql.substr(0, 60) + ")");
  }
}

std::unordered_map<std::string, std::string> Store::statuses() const {
  std::unordered_map<std::string, std::string> out;
  Statement s(db_, "SELECT hash, status FROM results");
  while (sqlite3_step(s.get()) == SQLITE_ROW) out.emplace(s.column(0), s.column(1));
  return out;
}

void Store::insert(const std::vector<Row>& rows) {
  if (rows.empty()) return;
  exec("BEGIN IMMEDIATE");
  try {
    Statement s(db_, std::string("INSERT INTO results(") + columns +
                         ") VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)" + upsert);
    for (const Row& r : rows) {
      sqlite3_reset(s.get());
      s.text(1, r.hash);
      s.text(2, r.params);
      if (r.result.empty()) {
        sqlite3_bind_null(s.get(), 3);
      } else {
        s.text(3, r.result);
      }
      s.text(4, r.status);
      s.text(5, r.error);
      s.text(6, r.started);
      s.text(7, r.finished);
      sqlite3_bind_double(s.get(), 8, r.seconds);
      s.text(9, r.host);
      s.text(10, r.version);
      s.text(11, r.timing);
      if (sqlite3_step(s.get()) != SQLITE_DONE)
        throw std::runtime_error(std::string("SQLite: ") + sqlite3_errmsg(db_));
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void Store::for_each(const std::function<void(const Row&)>& visit,
                     const std::string& status) const {
  Statement s(db_, std::string("SELECT ") + columns + " FROM results" +
                       (status.empty() ? "" : " WHERE status = ?") + " ORDER BY hash");
  if (!status.empty()) s.text(1, status);
  Row r;
  while (sqlite3_step(s.get()) == SQLITE_ROW) {
    r.hash = s.column(0);
    r.params = s.column(1);
    r.result = s.column(2);
    r.status = s.column(3);
    r.error = s.column(4);
    r.started = s.column(5);
    r.finished = s.column(6);
    r.seconds = sqlite3_column_double(s.get(), 7);
    r.host = s.column(8);
    r.version = s.column(9);
    r.timing = s.column(10);
    visit(r);
  }
}

std::size_t Store::count(const std::string& status) const {
  Statement s(db_, std::string("SELECT count(*) FROM results") +
                       (status.empty() ? "" : " WHERE status = ?"));
  if (!status.empty()) s.text(1, status);
  sqlite3_step(s.get());
  return static_cast<std::size_t>(sqlite3_column_int64(s.get(), 0));
}

void Store::set_meta(const std::string& key, const std::string& value) {
  Statement s(db_,
              "INSERT INTO meta(key, value) VALUES(?, ?) ON CONFLICT(key) DO UPDATE SET "
              "value = excluded.value");
  s.text(1, key);
  s.text(2, value);
  if (sqlite3_step(s.get()) != SQLITE_DONE)
    throw std::runtime_error(std::string("SQLite: ") + sqlite3_errmsg(db_));
}

std::optional<std::string> Store::meta(const std::string& key) const {
  Statement s(db_, "SELECT value FROM meta WHERE key = ?");
  s.text(1, key);
  if (sqlite3_step(s.get()) != SQLITE_ROW) return std::nullopt;
  return s.column(0);
}

std::size_t Store::merge_from(const std::string& other_path) {
  { Store check(other_path, true, "PARTS"); }  // a sound store, or one line naming it
  Statement attach(db_, "ATTACH DATABASE ? AS part");
  attach.text(1, other_path);
  if (sqlite3_step(attach.get()) != SQLITE_DONE)
    throw InputError("PARTS", "cannot attach " + other_path + ": " + sqlite3_errmsg(db_));
  std::size_t changed = 0;
  try {
    exec("BEGIN IMMEDIATE");
    // (WHERE true: SQLite's parser needs it between a SELECT and ON CONFLICT.)
    exec(std::string("INSERT INTO results(") + columns + ") SELECT " + columns +
         " FROM part.results WHERE true" + upsert);
    changed = static_cast<std::size_t>(sqlite3_changes(db_));
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_exec(db_, "DETACH DATABASE part", nullptr, nullptr, nullptr);
    throw;
  }
  exec("DETACH DATABASE part");
  return changed;
}

std::string Store::integrity() const {
  Statement s(db_, "PRAGMA integrity_check");
  return sqlite3_step(s.get()) == SQLITE_ROW ? s.column(0) : std::string("no answer");
}

}  // namespace restitution::sweep
