// The files the tool reads and writes (files.hpp): the input rule and the output-safety rule.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "restitution/files.hpp"

using namespace restitution;
namespace fs = std::filesystem;

namespace {

// A fresh directory under the system's temporary one, removed with the test.
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() /
          ("restitution_files_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

}  // namespace

TEST(Files, ReadInputTakesRegularFilesOfBoundedSize) {
  Scratch s;
  put(s.dir / "a.txt", "hello");
  EXPECT_EQ(files::read_input(s.dir / "a.txt", "--spec", 100), "hello");
  EXPECT_EQ(field_of([&] { files::read_input(s.dir / "a.txt", "--spec", 4); }), "--spec");
  EXPECT_EQ(field_of([&] { files::read_input(s.dir / "missing", "--spec", 100); }), "--spec");
  EXPECT_EQ(field_of([&] { files::read_input(s.dir, "--spec", 100); }), "--spec");
  ASSERT_EQ(::mkfifo((s.dir / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(field_of([&] { files::read_input(s.dir / "fifo", "--spec", 100); }), "--spec");
  EXPECT_TRUE(files::is_input(s.dir / "a.txt"));
  EXPECT_FALSE(files::is_input(s.dir / "fifo"));
}

TEST(Files, ParseJsonLimitsTheDepth) {
  EXPECT_EQ(files::parse_json("[[1]]", "f"), nlohmann::json::parse("[[1]]"));
  const std::string ok =
      std::string(files::json_depth_limit, '[') + std::string(files::json_depth_limit, ']');
  EXPECT_NO_THROW(files::parse_json(ok, "f"));
  const std::string deep(100000, '[');
  EXPECT_EQ(field_of([&] { files::parse_json(deep + std::string(100000, ']'), "f"); }), "f");
  EXPECT_EQ(field_of([&] { files::parse_json("{", "f"); }), "f");
}

TEST(Files, OutputRuleRefusesInputsNonRegularFilesAndOtherFilesWithoutForce) {
  Scratch s;
  const files::OutputRule rule{"--out", "CSV file", false, nullptr};
  EXPECT_NO_THROW(files::check_output(s.dir / "new.csv", rule));
  EXPECT_EQ(field_of([&] { files::check_output(s.dir / "no" / "such.csv", rule); }), "--out");
  put(s.dir / "old.csv", "x");
  EXPECT_EQ(field_of([&] { files::check_output(s.dir / "old.csv", rule); }), "--out");
  files::OutputRule forced = rule;
  forced.force = true;
  EXPECT_NO_THROW(files::check_output(s.dir / "old.csv", forced));
  ASSERT_EQ(::mkfifo((s.dir / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(field_of([&] { files::check_output(s.dir / "fifo", forced); }), "--out");
  EXPECT_EQ(field_of([&] { files::check_output(s.dir, forced); }), "--out");
  put(s.dir / "in.json", "{}");
  fs::create_hard_link(s.dir / "in.json", s.dir / "alias.json");
  files::note_input(s.dir / "in.json");
  EXPECT_EQ(field_of([&] { files::check_output(s.dir / "in.json", forced); }), "--out");
  // The same file under another name is still the input.
  EXPECT_EQ(field_of([&] { files::check_output(s.dir / "alias.json", forced); }), "--out");
  // A file of the same kind may be replaced without force.
  files::OutputRule kind = rule;
  kind.same_kind = [](const fs::path& p) { return slurp(p) == "x"; };
  EXPECT_NO_THROW(files::check_output(s.dir / "old.csv", kind));
}

TEST(Files, AtomicFileIsWholeOrAbsent) {
  Scratch s;
  const fs::path target = s.dir / "out.csv";
  put(target, "old");
  {
    files::AtomicFile f(target, {"--out", "CSV file", true, nullptr});
    f.write("new contents");
    EXPECT_EQ(slurp(target), "old");  // nothing changes before commit()
    f.commit();
  }
  EXPECT_EQ(slurp(target), "new contents");
  {
    files::AtomicFile f(target, {"--out", "CSV file", true, nullptr});
    f.write("abandoned");
  }  // no commit: the target stays, the temporary is gone
  EXPECT_EQ(slurp(target), "new contents");
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(s.dir)) ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST(Files, AtomicFileRefusesATargetThatBecameAFifo) {
  Scratch s;
  const fs::path target = s.dir / "out.csv";
  files::AtomicFile f(target, {"--out", "CSV file", true, nullptr});
  f.write("x");
  ASSERT_EQ(::mkfifo(target.c_str(), 0600), 0);
  EXPECT_THROW(f.commit(), InputError);
  EXPECT_TRUE(fs::is_fifo(target));
}
