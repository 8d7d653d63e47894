// State points and the solver table (points.hpp): typing and checking of the fields, and the
// identity rule that keeps stored points' hashes when a solver gains an option.
#include <gtest/gtest.h>

#include <algorithm>

#include "restitution/errors.hpp"
#include "restitution/points.hpp"
#include "run/canonical.hpp"

namespace restitution {
namespace {

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

TEST(Points, TheTableNamesEachSolverOnceAndFindsItByName) {
  std::vector<std::string> names;
  for (const Solver& s : solvers()) names.push_back(s.name);
  ASSERT_FALSE(names.empty());
  std::vector<std::string> sorted = names;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
  for (const std::string& n : names) EXPECT_EQ(solver(n).name, n);
  EXPECT_EQ(field_of([] { solver("nonsense"); }), "solver");
}

TEST(Points, FieldsAreTypedFromJsonOrText) {
  const Solver& hard = solver("hard");
  const Point a(hard, {{"n", 9}, {"k", 8}, {"engine", "modes"}});
  const Point b(hard, {{"n", "9"}, {"k", "8.0"}, {"engine", "modes"}});
  EXPECT_EQ(a.options().size("n"), 9u);
  EXPECT_EQ(a.options().number("k"), 8.0);
  EXPECT_EQ(a.hash(), b.hash());  // the command line's text and a spec's numbers agree
  EXPECT_TRUE(a.options().given("k"));
  EXPECT_FALSE(a.options().given("velocity"));
  EXPECT_EQ(a.options().number("velocity"), 1.0);                   // the default
  EXPECT_EQ(field_of([&] { Point(hard, {{"n", 1}}); }), "n");       // below its range
  EXPECT_EQ(field_of([&] { Point(hard, {{"n", 2.5}}); }), "n");     // not whole
  EXPECT_EQ(field_of([&] { Point(hard, {{"n", "1e2x"}}); }), "n");  // not a number
  EXPECT_EQ(field_of([&] { Point(hard, {{"velocity", -1}}); }), "velocity");
  EXPECT_EQ(field_of([&] { Point(hard, {{"engine", "fast"}}); }), "engine");   // not a choice
  EXPECT_EQ(field_of([&] { Point(hard, {{"reference", 1}}); }), "reference");  // not a flag
  EXPECT_EQ(field_of([&] { Point(hard, {{"colour", "red"}}); }), "colour");    // no such field
  // A run field (records, files) is the front end's, never a point's in a sweep.
  EXPECT_EQ(field_of([&] { Point(hard, {{"record", "impacts"}}); }), "record");
  EXPECT_NO_THROW(Point(hard, {{"record", "impacts"}}, true));
  // The solver's own check: a preset option for another preset.
  EXPECT_EQ(field_of([&] { Point(hard, {{"ratio", 0.3}}); }), "ratio");
}

TEST(Points, TheIdentityHoldsThePhysicsFieldsOnly) {
  const Solver& hard = solver("hard");
  const Point p(hard, {{"n", 20}, {"record", "impacts"}, {"out", "somewhere"}}, true);
  const nlohmann::json id = p.identity();
  EXPECT_EQ(id["solver"], "hard");
  EXPECT_FALSE(id["options"].contains("record"));
  EXPECT_FALSE(id["options"].contains("out"));
  EXPECT_FALSE(id["options"].contains("threads"));
  EXPECT_EQ(id["options"]["n"], 20);
  EXPECT_FALSE(id.contains("chain_files"));
  // The first store layout's every physics field is there, at its default too.
  for (const PointField& f : hard.fields) {
    if (f.role == FieldRole::physics) {
      EXPECT_TRUE(id["options"].contains(f.name)) << f.name;
    }
  }
  EXPECT_EQ(p.hash(), run::sha256_hex(run::canonical_json(id)));
}

TEST(Points, AnOptionAddedWithADefaultKeepsEveryStoredHash) {
  const Solver& original = solver("hard");
  const Point before(original, {{"n", 12}, {"velocity", 2}});
  Solver grown = original;
  PointField added;
  added.name = "new-option";
  added.type = FieldType::number;
  added.fallback = 0.5;
  added.since_first = false;  // (a field added after the first store layout)
  grown.fields.push_back(added);
  const Point same(grown, {{"n", 12}, {"velocity", 2}});
  const Point given_default(grown, {{"n", 12}, {"velocity", 2}, {"new-option", 0.5}});
  const Point other(grown, {{"n", 12}, {"velocity", 2}, {"new-option", 0.7}});
  EXPECT_EQ(same.hash(), before.hash());
  EXPECT_EQ(given_default.hash(), before.hash());  // the default, given: the same point
  EXPECT_NE(other.hash(), before.hash());          // another value: another point
  EXPECT_EQ(other.identity()["options"]["new-option"], 0.7);
  // A field of the first layout is always there: the same rule applied to it would have
  // changed nothing for stored points, but keeps their text as it was written.
  EXPECT_TRUE(same.identity()["options"].contains("velocity"));
}

}  // namespace
}  // namespace restitution
