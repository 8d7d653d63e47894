#include "store.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "restitution/errors.hpp"
#include "restitution/files.hpp"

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

// Every column a store's results table must have (a foreign or damaged file lacks some).
constexpr const char* required_columns[] = {"hash",  "params",  "result",   "status",
                                            "error", "started", "finished", "seconds",
                                            "host",  "version", "timing"};

// A prepared statement, finalized on every path. SQLite's errors here come from the file (a
// foreign schema, a full disk, a read-only or damaged file): InputError naming the option that
// named it, so the CLI prints one line and exits 2.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& field,
            const std::string& path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw InputError(field, files::shown(path) + ": SQLite: " + sqlite3_errmsg(db));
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

// The process holding a flock on the file (dev, ino), read from /proc/locks; 0 when unknown.
long lock_holder(const struct stat& info) {
  std::ifstream locks("/proc/locks");
  char want[64];
  std::snprintf(want, sizeof want, "%02x:%02x:%llu", major(info.st_dev), minor(info.st_dev),
                static_cast<unsigned long long>(info.st_ino));
  std::string id, kind, advisory, mode, file;
  long pid = 0;
  // "1: FLOCK  ADVISORY  WRITE 4242 fd:01:1234 0 EOF" (a blocked waiter has "->" after the id).
  for (std::string line; std::getline(locks, line);) {
    std::istringstream fields(line);
    if (!(fields >> id >> kind)) continue;
    if (kind == "->") continue;
    if (kind == "FLOCK" && fields >> advisory >> mode >> pid >> file && file == want) return pid;
  }
  return 0;
}

}  // namespace

Store::Store(const std::string& path, bool read_only, const std::string& field)
    : path_(path), field_(field) {
  // A FIFO or a device would block SQLite's open or read as garbage; a store being read must
  // exist.
  files::require_regular(path, field, read_only);
  // Its companions are inputs too: an export written over the log would lose its commits.
  for (const char* suffix : {"-wal", "-shm", "-journal"}) files::note_input(path + suffix);
  const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(field, "cannot open " + files::shown(path) + ": " + message);
  }
  sqlite3_busy_timeout(db_, 60000);  // another process's commit in progress: wait for it
  try {
    if (!read_only && sqlite3_db_readonly(db_, "main") == 1)
      throw InputError(field, files::shown(path) + " is read-only; a sweep writes its store");
    std::set<std::string> tables;
    {
      Statement list(db_, "SELECT name FROM sqlite_master WHERE type = 'table'", field_, path_);
      int rc = 0;
      while ((rc = sqlite3_step(list.get())) == SQLITE_ROW) tables.insert(list.column(0));
      if (rc != SQLITE_DONE) fail("cannot read it");
    }
    // Only an empty file becomes a store: tables are never added to another program's database.
    const bool fresh = tables.empty() && !read_only;
    if (!fresh) check_schema(tables);
    if (!read_only) {
      // WAL: readers never block the writer, and a commit is one append to the log; NORMAL
      // syncs at checkpoints only, which keeps every commit across a crash of the process
      // (a power cut may lose the last ones, never the file).
      exec("PRAGMA journal_mode=WAL");
      exec("PRAGMA synchronous=NORMAL");
      if (fresh) {
        exec(
            "CREATE TABLE IF NOT EXISTS results(hash TEXT PRIMARY KEY, params TEXT NOT NULL, "
            "result TEXT, status TEXT NOT NULL CHECK (status IN ('done', 'failed')), error TEXT, "
            "started TEXT, finished TEXT, seconds REAL, host TEXT, version TEXT, timing TEXT)");
        exec("CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT)");
      }
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Store::~Store() {
  sqlite3_close(db_);
  // Only now: closing any descriptor of the file releases SQLite's POSIX locks on it.
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void Store::check_schema(const std::set<std::string>& tables) const {
  if (tables.count("results") == 0 || tables.count("meta") == 0)
    throw InputError(field_, files::shown(path_) +
                                 " is not a sweep store (no results and meta "
                                 "tables)");
  std::set<std::string> have;
  Statement info(db_, "PRAGMA table_info(results)", field_, path_);
  while (sqlite3_step(info.get()) == SQLITE_ROW) have.insert(info.column(1));
  for (const char* column : required_columns) {
    if (have.count(column) == 0)
      throw InputError(field_, files::shown(path_) +
                                   " is not a sweep store (its results table has "
                                   "no column " +
                                   column + ")");
  }
}

void Store::fail(const std::string& what) const {
  throw InputError(field_, files::shown(path_) + ": " + what + ": SQLite: " + sqlite3_errmsg(db_));
}

void Store::lock() {
  if (lock_fd_ >= 0) return;
  // O_NONBLOCK: the file was checked to be regular, but it may have been swapped since.
  const int fd = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail("cannot lock it");
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    throw InputError(field_, files::shown(path_) + " is not a file");
  }
  // flock, not fcntl: SQLite's own locks are fcntl locks, which this would share and release.
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);  // (SQLite holds no lock between transactions: nothing of its is released)
    if (error == EWOULDBLOCK) {
      const long pid = lock_holder(info);
      throw InputError(field_, files::shown(path_) + " is in use by another sweep" +
                                   (pid > 0 ? " (pid " + std::to_string(pid) + ")" : "") +
                                   "; wait for it or use another store");
    }
    throw InputError(field_, "cannot lock " + files::shown(path_) + ": " + std::strerror(error));
  }
  lock_fd_ = fd;
}

void Store::exec(const std::string& sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error != nullptr ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw InputError(field_, files::shown(path_) + ": SQLite: " + message);
  }
}

std::unordered_map<std::string, std::string> Store::statuses() const {
  std::unordered_map<std::string, std::string> out;
  Statement s(db_, "SELECT hash, status FROM results", field_, path_);
  int rc = 0;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) out.emplace(s.column(0), s.column(1));
  if (rc != SQLITE_DONE) fail("cannot read its rows");
  return out;
}

void Store::insert(const std::vector<Row>& rows) {
  if (rows.empty()) return;
  exec("BEGIN IMMEDIATE");
  try {
    Statement s(db_,
                std::string("INSERT INTO results(") + columns +
                    ") VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)" + upsert,
                field_, path_);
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
      if (sqlite3_step(s.get()) != SQLITE_DONE) fail("cannot store a row");
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void Store::for_each(const std::function<void(const Row&)>& visit,
                     const std::string& status) const {
  Statement s(db_,
              std::string("SELECT ") + columns + " FROM results" +
                  (status.empty() ? "" : " WHERE status = ?") + " ORDER BY hash",
              field_, path_);
  if (!status.empty()) s.text(1, status);
  Row r;
  int rc = 0;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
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
  if (rc != SQLITE_DONE) fail("cannot read its rows");
}

std::size_t Store::count(const std::string& status) const {
  Statement s(
      db_,
      std::string("SELECT count(*) FROM results") + (status.empty() ? "" : " WHERE status = ?"),
      field_, path_);
  if (!status.empty()) s.text(1, status);
  if (sqlite3_step(s.get()) != SQLITE_ROW) fail("cannot count its rows");
  return static_cast<std::size_t>(sqlite3_column_int64(s.get(), 0));
}

void Store::set_meta(const std::string& key, const std::string& value) {
  Statement s(db_,
              "INSERT INTO meta(key, value) VALUES(?, ?) ON CONFLICT(key) DO UPDATE SET "
              "value = excluded.value",
              field_, path_);
  s.text(1, key);
  s.text(2, value);
  if (sqlite3_step(s.get()) != SQLITE_DONE) fail("cannot write its meta table");
}

std::optional<std::string> Store::meta(const std::string& key) const {
  Statement s(db_, "SELECT value FROM meta WHERE key = ?", field_, path_);
  s.text(1, key);
  if (sqlite3_step(s.get()) != SQLITE_ROW) return std::nullopt;
  return s.column(0);
}

std::size_t Store::merge_from(const std::string& other_path, const std::string& field) {
  { Store check(other_path, true, field); }  // a sound store, or one line naming it
  Statement attach(db_, "ATTACH DATABASE ? AS part", field, other_path);
  attach.text(1, other_path);
  if (sqlite3_step(attach.get()) != SQLITE_DONE)
    throw InputError(field,
                     "cannot attach " + files::shown(other_path) + ": " + sqlite3_errmsg(db_));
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
  Statement s(db_, "PRAGMA integrity_check", field_, path_);
  return sqlite3_step(s.get()) == SQLITE_ROW ? s.column(0) : std::string("no answer");
}

}  // namespace restitution::sweep
