#pragma once
// The rule of a claim row as data: a check, fixed in the code before the run, that the row's
// measured value is judged by. judge() is the only place a verdict comes from, so a row cannot
// say "agrees" for any reason but its measurement; `reproduce --rejudge FILE` runs it again on
// a claims.json (the tests change each measurement there and watch the verdict flip).
//
// A check is a JSON object {"test": ..., ...}, optionally with "of": a JSON pointer into the
// measured value (e.g. "/share") that the test reads instead of the whole value:
//   within        |x - target| <= abs, or |x / target - 1| <= rel
//   within_errors |x[value] - target| <= k x[error]  (x an object holding a value and its error)
//   >=, >, <=, <  x against bound;  ==  x equals value;  true  x is the boolean true
//   all, any      of "rules";  each  "rule" holds for every element of an array or object
// A row without a check (null) is "not checkable".
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace restitution::reproduction {

namespace check {
using json = nlohmann::json;
json within(double target, double abs_tolerance);
json within_relative(double target, double rel_tolerance);
json within_errors(double target, double k, const std::string& value, const std::string& error);
json at_least(double bound);
json above(double bound);
json at_most(double bound);
json below(double bound);
json equals(const json& value);
json is_true();
json all(std::vector<json> rules);
json any(std::vector<json> rules);
json each(json rule);
json of(const std::string& key, json rule);  // the rule applied to measured[key]
}  // namespace check

// "agrees", "disagrees" or, for a null check, "not checkable". Throws std::invalid_argument
// naming the test when the check is malformed or reads a value the measurement lacks.
std::string judge(const nlohmann::json& check, const nlohmann::json& measured);

// The check in words, e.g. "agrees if |x - 0.75| <= 0.03".
std::string describe(const nlohmann::json& check);

// How far the measurement is from the check's threshold, in units of the tolerance: positive
// where it agrees, negative where not. within: 1 - |x - target| / tolerance; within_errors:
// 1 - |x - target| / (k error); a bound b: (x - b) / |b| on the side that agrees (x itself for
// b = 0); all and each: the smallest; any: the largest. Null for a null check, an equality, or
// where the distance's sign is not the verdict's (an "all" that fails on an equality).
nlohmann::json margin(const nlohmann::json& check, const nlohmann::json& measured);

// The check with its tolerances multiplied by `factor`: within's abs or rel, within_errors' k,
// and an upper bound 0 < b < 1 (<=, <: a fraction such as 10 %, 3 % or 1e-12) scaled to
// factor b; bounds of 1 and above (qualitative thresholds: "below the plateau"), lower bounds
// and equalities stay as they are. The sensitivity table's "half" (0.5) and "double" (2) rules.
nlohmann::json scaled(const nlohmann::json& check, double factor);

}  // namespace restitution::reproduction
