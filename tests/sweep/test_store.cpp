// The store: a real SQLite file in WAL mode; done rows are never replaced, failures are; merges
// follow the same rule.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "restitution/errors.hpp"
#include "sweep/store.hpp"

namespace restitution::sweep {
namespace {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char pattern[] = "/tmp/restitution_store_XXXXXX";
    path = mkdtemp(pattern);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string file(const char* name) const { return (path / name).string(); }
};

Row row(const std::string& hash, const std::string& status, const std::string& result = "{}") {
  Row r;
  r.hash = hash;
  r.params = R"({"options":{},"solver":"hard"})";
  r.status = status;
  if (status == "done") r.result = result;
  r.error = status == "failed" ? "boom" : "";
  r.seconds = 0.25;
  return r;
}

TEST(Store, RoundTripsRowsInHashOrder) {
  const TempDir dir;
  Store s(dir.file("a.sqlite"));
  s.insert({row("b", "done", R"({"eta":0.5})"), row("a", "failed")});
  std::vector<Row> rows;
  s.for_each([&](const Row& r) { rows.push_back(r); });
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].hash, "a");
  EXPECT_EQ(rows[0].error, "boom");
  EXPECT_TRUE(rows[0].result.empty());
  EXPECT_EQ(rows[1].result, R"({"eta":0.5})");
  EXPECT_DOUBLE_EQ(rows[1].seconds, 0.25);
  EXPECT_EQ(s.count("done"), 1u);
  EXPECT_EQ(s.integrity(), "ok");
}

TEST(Store, DoneIsNeverReplacedFailedIs) {
  const TempDir dir;
  Store s(dir.file("a.sqlite"));
  s.insert({row("x", "done", R"({"eta":1})"), row("y", "failed")});
  s.insert({row("x", "failed"), row("y", "done", R"({"eta":2})")});
  const auto st = s.statuses();
  EXPECT_EQ(st.at("x"), "done");
  EXPECT_EQ(st.at("y"), "done");
  s.for_each([](const Row& r) {
    if (r.hash == "x") {
      EXPECT_EQ(r.result, R"({"eta":1})");
    }
  });
}

TEST(Store, IsWalAndReopens) {
  const TempDir dir;
  {
    Store s(dir.file("a.sqlite"));
    s.insert({row("x", "done")});
    s.set_meta("spec", "{}");
  }
  EXPECT_TRUE(std::filesystem::exists(dir.file("a.sqlite")));
  const Store again(dir.file("a.sqlite"), true);
  EXPECT_EQ(again.count(), 1u);
  EXPECT_EQ(again.meta("spec").value_or(""), "{}");
  EXPECT_FALSE(again.meta("nothing").has_value());
  std::ifstream header(dir.file("a.sqlite"), std::ios::binary);
  char bytes[20] = {};
  header.read(bytes, 20);
  EXPECT_EQ(std::string(bytes, 15), "SQLite format 3");
  EXPECT_EQ(bytes[18], 2);  // file format write version 2: WAL
}

TEST(Store, MergeFollowsTheSameRule) {
  const TempDir dir;
  Store a(dir.file("a.sqlite")), b(dir.file("b.sqlite")), out(dir.file("out.sqlite"));
  a.insert({row("1", "done"), row("2", "failed")});
  b.insert({row("2", "done"), row("3", "done")});
  EXPECT_EQ(out.merge_from(dir.file("a.sqlite")), 2u);
  EXPECT_EQ(out.merge_from(dir.file("b.sqlite")), 2u);  // 2 replaces its failure, 3 is new
  EXPECT_EQ(out.count(), 3u);
  EXPECT_EQ(out.count("done"), 3u);
  EXPECT_EQ(out.merge_from(dir.file("a.sqlite")), 0u);  // nothing new
}

TEST(Store, RefusesWhatIsNotAStore) {
  const TempDir dir;
  std::ofstream(dir.file("text.sqlite")) << "not a database at all, just text\n";
  EXPECT_THROW(Store(dir.file("text.sqlite")), InputError);
  EXPECT_THROW(Store(dir.file("missing.sqlite"), true), InputError);
  EXPECT_THROW(Store(dir.file("no/such/dir/x.sqlite")), InputError);
}

TEST(Store, LeavesAnotherProgramsDatabaseAlone) {
  const TempDir dir;
  {
    Store s(dir.file("a.sqlite"));  // a store, then made foreign: a table dropped
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(dir.file("a.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DROP TABLE meta; CREATE TABLE people(name TEXT)", nullptr, nullptr,
                         nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  EXPECT_THROW(Store(dir.file("a.sqlite")), InputError);
  ASSERT_EQ(sqlite3_open(dir.file("a.sqlite").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT count(*) FROM sqlite_master WHERE name = 'meta'", -1, &s, nullptr);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(s, 0), 0);  // no table added
  sqlite3_finalize(s);
  sqlite3_close(db);
}

TEST(Store, RefusesAResultsTableWithoutItsColumns) {
  const TempDir dir;
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(dir.file("a.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "CREATE TABLE results(hash TEXT PRIMARY KEY, params TEXT, status TEXT);"
                         "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT)",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  try {
    Store s(dir.file("a.sqlite"), true, "store");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "store");
    EXPECT_NE(std::string(e.what()).find("no column result"), std::string::npos) << e.what();
  }
}

TEST(Store, RefusesAFifoAtOnce) {
  const TempDir dir;
  ASSERT_EQ(mkfifo(dir.file("f").c_str(), 0600), 0);
  EXPECT_THROW(Store(dir.file("f")), InputError);  // (SQLite's open would wait for a writer)
  EXPECT_THROW(Store(dir.file("f"), true), InputError);
}

TEST(Store, OneSweepAtATimeReadersAlways) {
  const TempDir dir;
  Store first(dir.file("a.sqlite"));
  first.lock();
  first.insert({row("a", "done")});
  Store second(dir.file("a.sqlite"));
  try {
    second.lock();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is in use by another sweep (pid " +
                                         std::to_string(getpid()) + ")"),
              std::string::npos)
        << e.what();
  }
  const Store reader(dir.file("a.sqlite"), true);
  EXPECT_EQ(reader.count(), 1u);
  first.insert({row("b", "done")});  // (the refused lock released none of SQLite's locks)
  EXPECT_EQ(reader.count(), 2u);
}

}  // namespace
}  // namespace restitution::sweep
