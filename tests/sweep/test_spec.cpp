// The spec: axes, their order, ranges, zip, and a one-line error naming the key for each way a
// spec can be wrong.
#include <gtest/gtest.h>

#include "restitution/errors.hpp"
#include "sweep/spec.hpp"

namespace restitution::sweep {
namespace {

std::string error_field(const std::string& text, bool json = false) {
  try {
    parse_spec(text, json);
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(Spec, ProductLastAxisFastest) {
  const Spec s = parse_spec(R"(
solver = "hard"
[options]
preset = "random"
n = [10, 20]
seed = "1:3"
spread = 0.5
)",
                            false);
  EXPECT_EQ(s.solver, "hard");
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s.point(0),
            nlohmann::json::parse(R"({"n":10,"seed":1,"preset":"random","spread":0.5})"));
  EXPECT_EQ(s.point(1)["seed"], 2);
  EXPECT_EQ(s.point(3)["n"], 20);
  EXPECT_EQ(s.point(3)["seed"], 1);
  EXPECT_EQ(s.point(5)["seed"], 3);
}

TEST(Spec, ZipPairsTheAxes) {
  const Spec s = parse_spec(R"({"solver": "soft", "combine": "zip",
      "options": {"n": [10, 20, 30], "zeta": [0.1, 0.2, 0.3]}})",
                            true);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.point(2)["n"], 30);
  EXPECT_EQ(s.point(2)["zeta"], 0.3);
}

TEST(Spec, TomlAndJsonAreOneStructure) {
  const Spec t = parse_spec("solver = \"md\"\n[options]\nmass_spread = [0.1, 0.2]\nn = 5\n", false);
  const Spec j = parse_spec(R"({"solver":"md","options":{"mass-spread":[0.1,0.2],"n":5}})", true);
  ASSERT_EQ(t.size(), j.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(t.point(i), j.point(i));
  EXPECT_TRUE(t.point(0).contains("mass-spread"));  // underscores read as dashes
}

TEST(Spec, RangesAreInclusiveAndMayBeNegative) {
  const Spec s = parse_spec(R"({"solver":"hard","options":{"seed":"-2:2"}})", true);
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s.point(0)["seed"], -2);
  EXPECT_EQ(s.point(4)["seed"], 2);
  // A string with a colon that is not two integers is a string value.
  EXPECT_EQ(parse_spec(R"({"solver":"hard","options":{"chain":"a:b.json"}})", true).size(), 1u);
}

TEST(Spec, NoOptionsIsOnePoint) {
  EXPECT_EQ(parse_spec("solver = \"hard\"\n", false).size(), 1u);
}

TEST(Spec, EveryErrorNamesItsKey) {
  EXPECT_EQ(error_field("solver = \"hard\"\n[options]\nn = []\n"), "options.n");
  EXPECT_EQ(error_field("solver = \"hard\"\n[options]\nseed = \"5:1\"\n"), "options.seed");
  EXPECT_EQ(error_field("solver = \"hard\"\nsolvr = 1\n"), "solvr");
  EXPECT_EQ(error_field("[options]\nn = 1\n"), "solver");
  EXPECT_EQ(error_field("solver = 3\n"), "solver");
  EXPECT_EQ(error_field("solver = \"hard\"\ncombine = \"cross\"\n"), "combine");
  EXPECT_EQ(error_field("solver = \"hard\"\noptions = 3\n"), "options");
  EXPECT_EQ(error_field("solver = \"hard\"\n[options]\nn = [[1, 2]]\n"), "options.n");
  EXPECT_EQ(error_field("solver = \"hard\"\n[options.n]\nx = 1\n"), "options.n");
  EXPECT_EQ(error_field("solver = \"hard\"\n[options]\nd = 1979-05-27\n"), "options.d");
  EXPECT_EQ(
      error_field("solver = \"hard\"\ncombine = \"zip\"\n[options]\nn = [1, 2]\nseed = [1]\n"),
      "options.seed");
  EXPECT_EQ(error_field("solver = \"hard\"\n[options]\nmass_spread = 1\nmass-spread = 2\n"),
            "options.mass_spread");
  EXPECT_EQ(error_field("solver = \"hard\"\n[options\n"), "spec");
  EXPECT_EQ(error_field("{\"solver\": ", true), "spec");
  EXPECT_EQ(error_field("[1, 2]", true), "spec");
}

TEST(Spec, AtMostMaxPoints) {
  // 1001 x 1000 > 10^6 points; 1000 x 1000 is allowed.
  EXPECT_EQ(error_field("solver = \"hard\"\n[options]\nseed = \"1:1001\"\nn = \"1:1000\"\n"),
            "options");
  EXPECT_EQ(
      parse_spec("solver = \"hard\"\n[options]\nseed = \"1:1000\"\nn = \"1:1000\"\n", false).size(),
      max_points);
  EXPECT_EQ(error_field("solver = \"hard\"\n[options]\nseed = \"0:99999999999\"\n"),
            "options.seed");
}

TEST(Spec, TomlErrorSaysTheLine) {
  try {
    parse_spec("solver = \"hard\"\n\n[options]\nn = [1,\n", false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line"), std::string::npos) << e.what();
  }
}

std::string error_message(const std::string& text, bool json = false) {
  try {
    parse_spec(text, json);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string repeated(const std::string& part, int times, const std::string& between = "") {
  std::string out;
  for (int i = 0; i < times; ++i) out += (i > 0 ? between : "") + part;
  return out;
}

// toml++ recurses once per dotted part of a key (in parsing, not only in destroying): 10^5 parts
// would overflow the stack, so the text is measured first. Inline nesting is bounded the same.
TEST(Spec, DeepNestingIsRefusedBeforeParsing) {
  const std::string deep = "nested deeper than 64 levels";
  for (const std::string& text :
       {"solver = \"hard\"\n[" + repeated("a", 100000, ".") + "]\nx = 1\n",
        "solver = \"hard\"\n[[" + repeated("a", 100000, ".") + "]]\n",
        "solver = \"hard\"\n" + repeated("a", 100000, ".") + " = 1\n",
        "solver = \"hard\"\nx = {" + repeated("a", 100, ".") + " = 1}\n",
        "solver = \"hard\"\ncombine = " + repeated("[", 200) + repeated("]", 200) + "\n",
        "solver = \"hard\"\nx = " + repeated("{a = ", 100) + "1" + repeated("}", 100) + "\n"}) {
    EXPECT_NE(error_message(text).find(deep), std::string::npos) << text.substr(0, 80);
  }
  EXPECT_NE(
      error_message("{\"solver\": " + repeated("[", 100000) + repeated("]", 100000) + "}", true)
          .find(deep),
      std::string::npos);
  // Shallow enough: the ordinary errors (and the quoted dots and the floats are no keys).
  EXPECT_EQ(error_field("solver = \"hard\"\n[" + repeated("a", 60, ".") + "]\n"), "a");
  EXPECT_EQ(error_field("solver = \"hard\"\n\"" + repeated("a", 100, ".") + "\" = 1\n"),
            repeated("a", 100, "."));
  EXPECT_EQ(parse_spec("solver = \"hard\" # a.b.c\n[options]\n'x.y' = [1.5, 2.5]\n"
                       "spread = 0.25\n",
                       false)
                .axes.size(),
            1u);
}

TEST(Spec, ControlCharactersNeverReachAMessageRaw) {
  // (Two findings of the spec fuzzer: a key with a newline as a field, toml++'s description
  // quoting the character it read.)
  for (const auto& [text, json] : {std::pair<std::string, bool>{"{\"a\\nb\": 1}", true},
                                   {"{\"solver\": \"hard\", \"options\": {\"a\\nb\": 1}}", true},
                                   {"solver = n\n", false},
                                   {"solver = \"hard\"\n[options]\n\"a\\nb\" = 1\n", false}}) {
    const std::string message = error_message(text, json);
    EXPECT_FALSE(message.empty()) << text;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Spec, LongValuesAreCutInMessages) {
  const std::string message = error_message(
      "{\"solver\": \"hard\", \"combine\": \"" + std::string(100000, 'x') + "\"}", true);
  EXPECT_LT(message.size(), 200u) << message.substr(0, 200);
}

}  // namespace
}  // namespace restitution::sweep
