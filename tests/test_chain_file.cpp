// Chain files (chain_file.hpp): what they hold, their defaults, and one-line errors naming the
// field.
#include <gtest/gtest.h>

#include "restitution/chain_file.hpp"
#include "restitution/errors.hpp"

using namespace restitution;

namespace {
std::string field_of(const std::string& text) {
  try {
    chain_from_json(text);
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    return e.field();
  }
  return "no error";
}
}  // namespace

TEST(ChainFile, ReadsSpringsMassesSpacing) {
  const Chain c =
      chain_from_json(R"({"springs": [1, 2.5, 3], "masses": [1, 2, 3, 4], "spacing": 0.5})");
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c.springs, (std::vector<double>{1, 2.5, 3}));
  EXPECT_EQ(c.masses, (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(c.spacing, 0.5);
}

TEST(ChainFile, MassesDefaultToOne) {
  const Chain c = chain_from_json(R"({"springs": [1, 1]})");
  EXPECT_EQ(c.masses, (std::vector<double>{1, 1, 1}));
  EXPECT_TRUE(c.homogeneous());
}

TEST(ChainFile, BadFilesNameTheField) {
  EXPECT_EQ(field_of(R"({"springs": [1, 1)"), "chain file");                  // malformed
  EXPECT_EQ(field_of(R"([1, 2])"), "chain file");                             // not an object
  EXPECT_EQ(field_of(R"({"masses": [1, 1]})"), "springs");                    // missing
  EXPECT_EQ(field_of(R"({"springs": []})"), "n");                             // n = 1
  EXPECT_EQ(field_of(R"({"springs": [1, -2]})"), "springs[1]");               // negative
  EXPECT_EQ(field_of(R"({"springs": [1, 0]})"), "springs[1]");                // zero
  EXPECT_EQ(field_of(R"({"springs": [1, "a"]})"), "springs[1]");              // not a number
  EXPECT_EQ(field_of(R"({"springs": 3})"), "springs");                        // not an array
  EXPECT_EQ(field_of(R"({"springs": [1, 1], "masses": [1, 1]})"), "masses");  // wrong length
  EXPECT_EQ(field_of(R"({"springs": [1, 1], "masses": [1, 0, 1]})"), "masses[1]");
  EXPECT_EQ(field_of(R"({"springs": [1, 1e999]})"), "chain file");  // number overflow
  EXPECT_EQ(field_of(R"({"springs": [1], "spacing": -1})"), "spacing");
  EXPECT_EQ(field_of(R"({"springs": [1], "sprigns": [2]})"), "sprigns");  // unknown field
  EXPECT_EQ(field_of(R"({"": [1]})"), "\"\"");  // an empty key is still named
}

// Found by the fuzzer: the parser quotes all it read since the last token, here 4000 newlines.
TEST(ChainFile, MalformedFileErrorStaysShort) {
  try {
    chain_from_json(std::string(4000, '\n') + "m");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u) << e.what();
  }
}
