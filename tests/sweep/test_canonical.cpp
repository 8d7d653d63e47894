// A state point's identity: equal points share one text and one hash, whatever their spelling.
#include <gtest/gtest.h>

#include "run/canonical.hpp"

namespace restitution::sweep {
namespace {

TEST(Canonical, KeysSortedNoWhitespaceAtEveryDepth) {
  const auto a = nlohmann::json::parse(R"({"b": {"y": 1, "x": [2, {"q": 0, "p": 1}]}, "a": "s"})");
  EXPECT_EQ(canonical_json(a), R"({"a":"s","b":{"x":[2,{"p":1,"q":0}],"y":1}})");
}

TEST(Canonical, IntegralNumbersAreIntegers) {
  // TOML's `k = 1.0` and the CLI default "1" must be the same point.
  EXPECT_EQ(canonical_json(nlohmann::json{{"k", 1.0}}), canonical_json(nlohmann::json{{"k", 1}}));
  EXPECT_EQ(canonical_json(nlohmann::json(-3.0)), "-3");
  EXPECT_EQ(canonical_json(nlohmann::json(0.1)), "0.1");       // shortest round trip
  EXPECT_EQ(canonical_json(nlohmann::json(1e300)), "1e+300");  // beyond 2^53: left a double
  EXPECT_EQ(canonical_json(nlohmann::json(0.5)), "0.5");
}

TEST(Canonical, DifferentValuesDifferentText) {
  EXPECT_NE(canonical_json(nlohmann::json{{"n", 10}}), canonical_json(nlohmann::json{{"n", "10"}}));
  EXPECT_NE(canonical_json(nlohmann::json{{"x", true}}), canonical_json(nlohmann::json{{"x", 1}}));
}

TEST(Sha256, KnownVectors) {  // FIPS 180-2 examples
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

}  // namespace
}  // namespace restitution::sweep
