// Summaries against closed forms; exports with the varying options as columns.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>

#include "restitution/errors.hpp"
#include "sweep/report.hpp"

namespace restitution::sweep {
namespace {

struct Report : ::testing::Test {
  std::filesystem::path dir;
  std::unique_ptr<Store> store;
  void SetUp() override {
    char pattern[] = "/tmp/restitution_report_XXXXXX";
    dir = mkdtemp(pattern);
    store = std::make_unique<Store>((dir / "s.sqlite").string());
    // Two groups: n = 10 with eta = 1..100, n = 20 with eta = 2 * (1..100); one failure.
    std::vector<Row> rows;
    for (int n : {10, 20}) {
      for (int i = 1; i <= 100; ++i) {
        Row r;
        r.hash = std::to_string(n) + "-" + std::to_string(i);
        r.params = nlohmann::json{{"solver", "hard"}, {"options", {{"n", n}, {"seed", i}}}}.dump();
        r.result = nlohmann::json{{"eta", n == 10 ? i : 2 * i}, {"nested", {{"x", i}}}}.dump();
        r.status = "done";
        rows.push_back(r);
      }
    }
    Row f;
    f.hash = "failed";
    f.params = nlohmann::json{{"solver", "hard"}, {"options", {{"n", 30}, {"seed", 1}}}}.dump();
    f.status = "failed";
    f.error = "boom, it said";
    rows.push_back(f);
    store->insert(rows);
  }
  void TearDown() override {
    store.reset();
    std::filesystem::remove_all(dir);
  }
};

TEST_F(Report, SummaryMatchesClosedForms) {
  const auto groups = summarize_store(*store, {"n"}, "eta");
  ASSERT_EQ(groups.size(), 2u);  // the failed row is no group
  const Summary& s = groups[0].stats;
  EXPECT_EQ(groups[0].group, nlohmann::json::array({10}));
  EXPECT_EQ(s.count, 100u);
  EXPECT_DOUBLE_EQ(s.mean, 50.5);
  // Sample variance of 1..N: N (N + 1) / 12.
  EXPECT_NEAR(s.std, std::sqrt(100.0 * 101.0 / 12.0), 1e-12);
  EXPECT_NEAR(s.sem, s.std / 10.0, 1e-14);
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 100);
  EXPECT_NEAR(s.q05, 1 + 0.05 * 99, 1e-12);  // linear between order statistics
  EXPECT_NEAR(s.q50, 50.5, 1e-12);
  EXPECT_NEAR(s.q95, 1 + 0.95 * 99, 1e-12);
  EXPECT_NEAR(groups[1].stats.mean, 101.0, 1e-12);
  const auto all = summarize_store(*store, {}, "nested/x");
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].stats.count, 200u);
}

TEST_F(Report, SummaryErrorsNameTheOption) {
  try {
    summarize_store(*store, {"spread"}, "eta");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--group-by");
  }
  try {
    summarize_store(*store, {"n"}, "missing");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--key");
  }
}

TEST_F(Report, CsvHasTheVaryingOptionsAndQuotesErrors) {
  std::ostringstream out;
  export_csv(*store, {"eta", "nested/x"}, out);
  std::istringstream lines(out.str());
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  EXPECT_EQ(header, "hash,status,n,seed,eta,nested/x,error");
  EXPECT_EQ(first, "10-1,done,10,1,1,1,");  // ordered by n, then seed
  EXPECT_NE(out.str().find(",\"boom, it said\"\n"), std::string::npos);
  std::size_t count = 0;
  for (std::string line; std::getline(lines, line);) ++count;
  EXPECT_EQ(count, 200u);  // 201 rows in all
}

TEST_F(Report, JsonlCutsTheResultToTheKeys) {
  std::ostringstream out;
  export_jsonl(*store, {"eta"}, out);
  std::istringstream lines(out.str());
  std::string line;
  std::getline(lines, line);
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["result"], nlohmann::json({{"eta", 1}}));
  EXPECT_EQ(j["options"]["n"], 10);
}

// A hostile store's rows: text that is not JSON, nesting past any result's, params without
// options. Each is one InputError naming the store and the row, never a crash.
TEST_F(Report, HostileRowsAreInputErrors) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  for (const auto& [params, result] : std::vector<std::pair<std::string, std::string>>{
           {R"({"options":{"n":10},"solver":"hard"})", "{\"eta\": " + deep + "}"},
           {R"({"options":{"n":10},"solver":"hard"})", "{\"eta\": "},
           {"{\"options\": " + deep + "}", "{\"eta\": 1}"},
           {"[1]", "{\"eta\": 1}"}}) {
    Store hostile((dir / "h.sqlite").string(), false, "store");
    Row r;
    r.hash = "hostile-row-hash";
    r.params = params;
    r.result = result;
    r.status = "done";
    hostile.insert({r});
    std::ostringstream out;
    for (const auto& report : std::vector<std::function<void()>>{
             [&] { stored_points(hostile); }, [&] { summarize_store(hostile, {}, "eta"); },
             [&] { export_jsonl(hostile, {}, out); }}) {
      try {
        report();
        ADD_FAILURE() << params.substr(0, 40) << " " << result.substr(0, 40);
      } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "store");
        EXPECT_NE(std::string(e.what()).find("row hostile-row"), std::string::npos) << e.what();
      }
    }
    std::filesystem::remove(dir / "h.sqlite");
    std::filesystem::remove(dir / "h.sqlite-wal");
    std::filesystem::remove(dir / "h.sqlite-shm");
  }
}

}  // namespace
}  // namespace restitution::sweep
