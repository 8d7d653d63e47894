// `restitution sweep summary`: statistics of a result key per group of options.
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

int sweep_summary(const std::string& summary_store, const std::string& group_by_text,
                  const std::string& key, const std::string& summary_format) {
  const sweep::Store store(summary_store, true, "store");
  const std::vector<std::string> group_by = split(group_by_text);
  const std::vector<sweep::GroupSummary> groups = sweep::summarize_store(store, group_by, key);
  const auto number = [](double v) { return fmt::format("{:.9g}", v); };
  if (summary_format == "json") {
    nlohmann::json out = nlohmann::json::array();
    for (const sweep::GroupSummary& g : groups) {
      nlohmann::json group = nlohmann::json::object();
      for (std::size_t i = 0; i < group_by.size(); ++i) group[group_by[i]] = g.group[i];
      const Summary& s = g.stats;
      out.push_back({{"group", group},
                     {"key", key},
                     {"count", s.count},
                     {"mean", s.mean},
                     {"std", s.std},
                     {"sem", s.sem},
                     {"min", s.min},
                     {"max", s.max},
                     {"q05", s.q05},
                     {"q50", s.q50},
                     {"q95", s.q95}});
    }
    print_json(out, false);
    return 0;
  }
  const bool csv = summary_format == "csv";
  const std::vector<std::string> stats{"count", "mean", "std", "sem", "min",
                                       "max",   "q05",  "q50", "q95"};
  std::vector<std::vector<std::string>> table;
  std::vector<std::string> header = group_by;
  header.insert(header.end(), stats.begin(), stats.end());
  table.push_back(header);
  for (const sweep::GroupSummary& g : groups) {
    std::vector<std::string> row;
    for (const nlohmann::json& v : g.group)
      row.push_back(v.is_string() ? v.get<std::string>() : v.dump());
    const Summary& s = g.stats;
    row.push_back(std::to_string(s.count));
    for (double v : {s.mean, s.std, s.sem, s.min, s.max, s.q05, s.q50, s.q95})
      row.push_back(number(v));
    table.push_back(row);
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& row : table)
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  if (!csv)
    fmt::print("{} per group ({} done rows)\n", key, [&] {
      std::size_t n = 0;
      for (const auto& g : groups) n += g.stats.count;
      return n;
    }());
  for (const auto& row : table) {
    std::string line;
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (csv) {
        line += (i ? "," : "") + row[i];
      } else {
        line += fmt::format("{:>{}}  ", row[i], width[i]);
      }
    }
    line.erase(line.find_last_not_of(' ') + 1);
    fmt::print("{}\n", line);
  }
  return 0;
}

}  // namespace restitution::cli
