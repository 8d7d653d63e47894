// `restitution sweep status`: done, failed and pending points of a store against a spec.
#include <fmt/core.h>

#include <algorithm>
#include <iostream>
#include <optional>
#include <unordered_map>

#include "output.hpp"
#include "progress.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/threads.hpp"
#include "restitution/vocabulary.hpp"
#include "sweep/report.hpp"
#include "sweep/runner.hpp"
#include "sweep_subcommands.hpp"

namespace restitution::cli {
namespace {

// "I of K" from the store's meta.
std::pair<std::size_t, std::size_t> stored_task(const sweep::Store& store) {
  std::size_t i = 0, k = 1;
  if (const auto t = store.meta("task")) std::sscanf(t->c_str(), "%zu of %zu", &i, &k);
  return {i, std::max<std::size_t>(k, 1)};
}

}  // namespace

int sweep_status(const std::string& status_store, const std::string& status_spec, bool as_json) {
  const sweep::Store store(status_store, true, "store");
  std::optional<sweep::Spec> spec;
  if (!status_spec.empty()) {
    spec = sweep::read_spec(status_spec);
  } else if (const auto text = store.meta("spec")) {
    spec = sweep::parse_spec(*text, true);
  }
  const auto [index, count] = stored_task(store);
  std::size_t done = 0, failed = 0, pending = 0, outside = 0, not_final = 0, points = 0;
  const auto statuses = store.statuses();
  std::unordered_map<std::string, bool> in_spec;
  if (spec) {
    const sweep::SweepPlan plan = sweep::plan_sweep(*spec, static_cast<unsigned>(free_cores()),
                                                    index, count, [] { return interrupted(); });
    points = plan.points.size();
    for (const sweep::PlannedPoint& p : plan.points) {
      in_spec[p.hash] = true;
      const auto it = statuses.find(p.hash);
      if (it == statuses.end()) ++pending;
    }
  }
  std::vector<std::pair<std::string, std::string>> failures;
  store.for_each([&](const sweep::Row& r) {
    if (spec && !in_spec.count(r.hash)) ++outside;
    if (r.status == "failed") {
      ++failed;
      if (failures.size() < 5) failures.emplace_back(r.hash, r.error);
      return;
    }
    ++done;
    const nlohmann::json result = sweep::stored_result(store, r);
    const auto reason = result.is_object() ? result.find("stop_reason") : result.end();
    if (!result.is_object() ||
        (reason != result.end() &&
         !(reason->is_string() &&
           is_final(from_string<StopReason>(reason->get<std::string>(), "stop_reason")))))
      ++not_final;
  });
  if (as_json) {
    nlohmann::json f = nlohmann::json::array();
    for (const auto& [hash, error] : failures) f.push_back({{"hash", hash}, {"error", error}});
    print_json({{"store", status_store},
                {"spec_points", spec ? nlohmann::json(points) : nlohmann::json()},
                {"done", done},
                {"failed", failed},
                {"pending", spec ? nlohmann::json(pending) : nlohmann::json()},
                {"not_in_spec", outside},
                {"not_final", not_final},
                {"task_index", index},
                {"task_count", count},
                {"failures", f}},
               false);
    return 0;
  }
  fmt::print("{}: {} rows", status_store, done + failed);
  if (spec)
    fmt::print(" against a spec of {} points ({}, task {} of {})", points, spec->solver, index,
               count);
  fmt::print("\n  done     {}{}\n  failed   {}\n", done,
             not_final > 0
                 ? fmt::format(" ({} not final: stopped before the end was proved)", not_final)
                 : "",
             failed);
  if (spec) fmt::print("  pending  {}\n", pending);
  if (outside > 0) fmt::print("  not in the spec  {}\n", outside);
  for (const auto& [hash, error] : failures)
    fmt::print("  failed {}: {}\n", hash.substr(0, 12), error);
  return 0;
}

}  // namespace restitution::cli
