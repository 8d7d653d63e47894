// The store: a real SQLite file in WAL mode; done rows are never replaced, failures are; merges
// follow the same rule.
#include <gtest/gtest.h>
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

}  // namespace
}  // namespace restitution::sweep
