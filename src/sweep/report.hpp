#pragma once
// What a store says: its rows as CSV or JSON Lines, and statistics of a result key per group of
// options (`restitution sweep export`, `sweep summary`, Python's Store).
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "restitution/stats.hpp"
#include "sweep/store.hpp"

namespace restitution::sweep {

// A stored row, read: its state point's options and its result (null when failed).
struct StoredPoint {
  std::string hash, status, error;
  nlohmann::json options, result;
};
// A row's result, parsed (depth-limited): InputError naming the store and the row when it is not
// JSON or nested too deeply (a hostile or damaged store); null for an empty result.
nlohmann::json stored_result(const Store& store, const Row& row);

// Every row (InputError as stored_result's for a hostile one), ordered by the options that vary across the store (then by hash).
std::vector<StoredPoint> stored_points(const Store& store);
// The option keys whose values differ between rows, in sorted order.
std::vector<std::string> varying_options(const std::vector<StoredPoint>& points);

// A result's value for a key: a top-level field ("eta"), or a path into nested ones
// ("timing/dynamics_s", "check_digits/digits"); null when absent.
nlohmann::json result_value(const nlohmann::json& result, const std::string& key);

// CSV: hash, status, the varying options, the keys, error (one header line). JSON Lines: one
// {"hash", "status", "options", "result"[, "error"]} per row, result cut to the keys if any.
void export_csv(const Store& store, const std::vector<std::string>& keys, std::ostream& out);
void export_jsonl(const Store& store, const std::vector<std::string>& keys, std::ostream& out);

struct GroupSummary {
  nlohmann::json group;  // the group's option values, in group_by order
  Summary stats;
};
// The done rows grouped by the options group_by (every row one group when empty): the
// statistics of `key` per group, groups in ascending order. InputError naming --group-by or
// --key when a row lacks the option or the key is not a number.
std::vector<GroupSummary> summarize_store(const Store& store,
                                          const std::vector<std::string>& group_by,
                                          const std::string& key);

}  // namespace restitution::sweep
