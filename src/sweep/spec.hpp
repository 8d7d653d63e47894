#pragma once
// A sweep's spec: the solver, and its options where a list or an "A:B" range is an axis.
//
//   solver = "hard"          # a solver of the table that sweeps (points.hpp)
//   combine = "product"      # every combination of the axes; "zip": the i-th of each
//   [options]                # any long option of the solver, without the dashes
//   n = [100, 1000]
//   seed = "1:1000"          # inclusive integer range
//
// TOML (toml++), or the same structure as JSON. Option names take dashes or underscores
// (mass-spread = mass_spread); axes run in sorted key order, the last one fastest.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace restitution::sweep {

// The most points one spec may have: a million points are a day of n = 1000 runs on a laptop
// core, and the plan of a sweep keeps a hash per point in memory.
inline constexpr std::size_t max_points = 1'000'000;

struct Axis {
  std::string key;
  std::vector<nlohmann::json> values;
};

struct Spec {
  std::string solver;
  bool zip = false;
  nlohmann::json fixed = nlohmann::json::object();  // the options with one value
  std::vector<Axis> axes;
  nlohmann::json as_given;  // the spec itself, as JSON (stored with the results)

  std::size_t size() const;                   // the number of points
  nlohmann::json point(std::size_t i) const;  // point i's options: fixed plus its axis values
};

// Every error is an InputError naming the key ("options.seed", "combine", "spec" for the file
// itself): an unknown key, a wrong type, an empty axis, a range with B < A, zip axes of unequal
// length, more than max_points points.
Spec parse_spec(const std::string& text, bool is_json);
Spec spec_from_json(const nlohmann::json& spec);
// A file: JSON when it ends in .json or starts with '{', else TOML.
Spec read_spec(const std::string& path);

}  // namespace restitution::sweep
