#include "reproduce/rules.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace restitution::reproduction {

using json = nlohmann::json;

namespace check {
json within(double target, double abs_tolerance) {
  return {{"test", "within"}, {"target", target}, {"abs", abs_tolerance}};
}
json within_relative(double target, double rel_tolerance) {
  return {{"test", "within"}, {"target", target}, {"rel", rel_tolerance}};
}
json within_errors(double target, double k, const std::string& value, const std::string& error) {
  return {
      {"test", "within_errors"}, {"target", target}, {"k", k}, {"value", value}, {"error", error}};
}
json at_least(double bound) {
  return {{"test", ">="}, {"bound", bound}};
}
json above(double bound) {
  return {{"test", ">"}, {"bound", bound}};
}
json at_most(double bound) {
  return {{"test", "<="}, {"bound", bound}};
}
json below(double bound) {
  return {{"test", "<"}, {"bound", bound}};
}
json equals(const json& value) {
  return {{"test", "=="}, {"value", value}};
}
json is_true() {
  return {{"test", "true"}};
}
json all(std::vector<json> rules) {
  return {{"test", "all"}, {"rules", std::move(rules)}};
}
json any(std::vector<json> rules) {
  return {{"test", "any"}, {"rules", std::move(rules)}};
}
json each(json rule) {
  return {{"test", "each"}, {"rule", std::move(rule)}};
}
json of(const std::string& key, json rule) {
  rule["of"] = "/" + key;
  return rule;
}
}  // namespace check

namespace {

[[noreturn]] void malformed(const json& c, const std::string& why) {
  throw std::invalid_argument("claim check " + c.dump() + ": " + why);
}

double number(const json& c, const json& x) {
  if (!x.is_number()) malformed(c, "needs a number, the measurement is " + x.dump());
  return x.get<double>();
}

double field(const json& c, const char* key) {
  if (!c.contains(key) || !c[key].is_number())
    malformed(c, std::string("no number \"") + key + "\"");
  return c[key].get<double>();
}

bool holds(const json& c, const json& measured) {
  if (!c.is_object() || !c.contains("test") || !c["test"].is_string()) malformed(c, "no test");
  const json* x = &measured;
  if (c.contains("of")) {
    if (!c["of"].is_string() || c["of"].get<std::string>().rfind('/', 0) != 0)
      malformed(c, "\"of\" is not a JSON pointer (\"/key\")");
    const json::json_pointer at(c["of"].get<std::string>());
    if (!measured.contains(at)) malformed(c, "the measurement has no " + c["of"].dump());
    x = &measured.at(at);
  }
  const std::string test = c["test"];
  // NaN compares false everywhere below, so a measurement that is not a number never agrees.
  if (test == "within") {
    const double v = number(c, *x), target = field(c, "target");
    if (c.contains("abs")) return std::abs(v - target) <= field(c, "abs");
    if (c.contains("rel")) return std::abs(v / target - 1) <= field(c, "rel");
    malformed(c, "within needs abs or rel");
  }
  if (test == "within_errors") {
    if (!x->is_object()) malformed(c, "within_errors needs an object");
    const auto key = [&](const char* k) {
      if (!c.contains(k) || !c[k].is_string() || !x->contains(c[k].get<std::string>()))
        malformed(c, std::string("the measurement has no ") + k);
      return number(c, (*x)[c[k].get<std::string>()]);
    };
    return std::abs(key("value") - field(c, "target")) <= field(c, "k") * key("error");
  }
  if (test == ">=") return number(c, *x) >= field(c, "bound");
  if (test == ">") return number(c, *x) > field(c, "bound");
  if (test == "<=") return number(c, *x) <= field(c, "bound");
  if (test == "<") return number(c, *x) < field(c, "bound");
  if (test == "==") {
    if (!c.contains("value")) malformed(c, "== needs a value");
    return *x == c["value"];
  }
  if (test == "true") {
    if (!x->is_boolean()) malformed(c, "true needs a boolean");
    return x->get<bool>();
  }
  if (test == "all" || test == "any") {
    if (!c.contains("rules") || !c["rules"].is_array() || c["rules"].empty())
      malformed(c, test + " needs rules");
    for (const json& r : c["rules"])
      if (holds(r, *x) != (test == "all")) return test == "any";
    return test == "all";
  }
  if (test == "each") {
    if (!c.contains("rule") || !(x->is_array() || x->is_object()) || x->empty())
      malformed(c, "each needs a rule and a non-empty array or object");
    for (const json& element : *x)
      if (!holds(c["rule"], element)) return false;
    return true;
  }
  malformed(c, "unknown test");
}

std::string num(const json& v) {
  return v.is_number_float() ? fmt::format("{:.6g}", v.get<double>()) : v.dump();
}

std::string words(const json& c) {
  std::string x = "x";
  if (c.contains("of")) x = c["of"].get<std::string>().substr(1);
  const std::string test = c["test"];
  if (test == "within" && c.contains("abs"))
    return fmt::format("|{} - {}| <= {}", x, num(c["target"]), num(c["abs"]));
  if (test == "within")
    return fmt::format("|{} / {} - 1| <= {}", x, num(c["target"]), num(c["rel"]));
  if (test == "within_errors")
    return fmt::format("|{} - {}| <= {} {}", c["value"].get<std::string>(), num(c["target"]),
                       num(c["k"]), c["error"].get<std::string>());
  if (test == "==") return x + " = " + num(c["value"]);
  if (test == "true") return x;
  if (test == "all" || test == "any") {
    std::string s;
    for (const json& r : c["rules"])
      s += (s.empty() ? "" : (test == "all" ? " and " : " or ")) + words(r);
    return "(" + s + ")";
  }
  if (test == "each") return "for each " + x + ": " + words(c["rule"]);
  return fmt::format("{} {} {}", x, test, num(c["bound"]));
}

// The measured value a check reads (its "of" pointer applied).
const json& operand(const json& c, const json& measured) {
  if (!c.contains("of")) return measured;
  const json::json_pointer at(c["of"].get<std::string>());
  if (!measured.contains(at)) malformed(c, "the measurement has no " + c["of"].dump());
  return measured.at(at);
}

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double margin_of(const json& c, const json& measured) {
  // holds() first: it throws for a malformed check, which all/any's short circuit would
  // otherwise leave unread until here.
  holds(c, measured);
  const json& x = operand(c, measured);
  const std::string test = c["test"];
  if (test == "within") {
    const double v = number(c, x), target = field(c, "target");
    if (c.contains("abs")) return 1 - std::abs(v - target) / field(c, "abs");
    return 1 - std::abs(v / target - 1) / field(c, "rel");
  }
  if (test == "within_errors") {
    const double v = number(c, x[c["value"].get<std::string>()]);
    const double e = number(c, x[c["error"].get<std::string>()]);
    return 1 - std::abs(v - field(c, "target")) / (field(c, "k") * e);
  }
  if (test == ">=" || test == ">" || test == "<=" || test == "<") {
    const double v = number(c, x), b = field(c, "bound");
    const double above = test[0] == '>' ? v - b : b - v;
    return b == 0 ? above : above / std::abs(b);
  }
  if (test == "all" || test == "any") {
    double m = test == "all" ? inf : -inf;
    for (const json& r : c["rules"]) {
      const double sub = margin_of(r, x);
      if (std::isnan(sub)) continue;
      m = test == "all" ? std::min(m, sub) : std::max(m, sub);
    }
    return std::isinf(m) ? nan : m;
  }
  if (test == "each") {
    double m = inf;
    for (const json& element : x) {
      const double sub = margin_of(c["rule"], element);
      if (!std::isnan(sub)) m = std::min(m, sub);
    }
    return std::isinf(m) ? nan : m;
  }
  return nan;  // == and true: met or not, no distance
}

}  // namespace

json margin(const json& check, const json& measured) {
  if (check.is_null()) return nullptr;
  const double m = margin_of(check, measured);
  // A distance whose sign is not the verdict's (an "all" failing on an equality the margin
  // skips, a strict bound met with equality) is no distance: none is given.
  if (!std::isfinite(m) || (m > 0) != holds(check, measured) || m == 0) return nullptr;
  return m;
}

json scaled(const json& check, double factor) {
  if (check.is_null() || !check.is_object() || !check.contains("test")) return check;
  json c = check;
  const std::string test = c["test"];
  if (test == "within") {
    for (const char* key : {"abs", "rel"})
      if (c.contains(key) && c[key].is_number()) c[key] = c[key].get<double>() * factor;
  } else if (test == "within_errors" && c.contains("k") && c["k"].is_number()) {
    c["k"] = c["k"].get<double>() * factor;
  } else if ((test == "<=" || test == "<") && c.contains("bound") && c["bound"].is_number() &&
             c["bound"].get<double>() > 0 && c["bound"].get<double>() < 1) {
    c["bound"] = c["bound"].get<double>() * factor;
  } else if ((test == "all" || test == "any") && c.contains("rules") && c["rules"].is_array()) {
    for (json& r : c["rules"]) r = scaled(r, factor);
  } else if (test == "each" && c.contains("rule")) {
    c["rule"] = scaled(c["rule"], factor);
  }
  return c;
}

std::string judge(const json& check, const json& measured) {
  if (check.is_null()) return "not checkable";
  return holds(check, measured) ? "agrees" : "disagrees";
}

std::string describe(const json& check) {
  if (check.is_null()) return "nothing to compare";
  std::string s = words(check);
  if (s.size() > 1 && s.front() == '(' && s.back() == ')') s = s.substr(1, s.size() - 2);
  return "agrees if " + s;
}

}  // namespace restitution::reproduction
