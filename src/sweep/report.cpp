#include "report.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "restitution/errors.hpp"
#include "restitution/files.hpp"

namespace restitution::sweep {
namespace {

// A row's JSON column, parsed with the depth limit: a hostile store's text (not JSON, nested
// deeper than any result) is an InputError naming the store and the row, never a dump or a
// destructor recursing past the stack.
nlohmann::json row_json(const Store& store, const Row& r, const char* column,
                        const std::string& text) {
  try {
    return files::parse_json(text, "store");
  } catch (const InputError& e) {
    throw InputError(store.field(), files::shown(store.path()) + ": row " +
                                        files::shown(r.hash.substr(0, 12)) + ": " + column + ": " +
                                        e.message());
  }
}

// A row's options: params must be {"options": {...}, ...}.
nlohmann::json row_options(const Store& store, const Row& r) {
  const nlohmann::json params = row_json(store, r, "params", r.params);
  const auto it = params.is_object() ? params.find("options") : params.end();
  if (!params.is_object() || it == params.end() || !it->is_object())
    throw InputError(store.field(), files::shown(store.path()) + ": row " +
                                        files::shown(r.hash.substr(0, 12)) +
                                        ": params: not an object with options");
  return *it;
}

// A value in a message: its JSON, cut short (a value may be megabytes).
std::string brief(const nlohmann::json& v) {
  std::string text = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 60) text = text.substr(0, 60) + "...";
  return text;
}

// A cell: numbers in their shortest round-trip form, strings quoted when they must be.
std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) return format_number(v.get<double>());
  if (!v.is_string()) return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  const std::string s = v.get<std::string>();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string quoted = "\"";
  for (char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

nlohmann::json stored_result(const Store& store, const Row& row) {
  return row.result.empty() ? nlohmann::json() : row_json(store, row, "result", row.result);
}

std::vector<StoredPoint> stored_points(const Store& store) {
  std::vector<StoredPoint> points;
  store.for_each([&](const Row& r) {
    StoredPoint p;
    p.hash = r.hash;
    p.status = r.status;
    p.error = r.error;
    p.options = row_options(store, r);
    p.result = r.result.empty() ? nlohmann::json() : row_json(store, r, "result", r.result);
    points.push_back(std::move(p));
  });
  const std::vector<std::string> vary = varying_options(points);
  std::stable_sort(points.begin(), points.end(), [&](const StoredPoint& a, const StoredPoint& b) {
    for (const std::string& k : vary) {
      const nlohmann::json& x = a.options.contains(k) ? a.options[k] : nlohmann::json();
      const nlohmann::json& y = b.options.contains(k) ? b.options[k] : nlohmann::json();
      if (x != y) return x < y;
    }
    return false;
  });
  return points;
}

std::vector<std::string> varying_options(const std::vector<StoredPoint>& points) {
  std::map<std::string, std::set<std::string>> values;
  for (const StoredPoint& p : points) {
    for (const auto& [key, value] : p.options.items()) values[key].insert(value.dump());
  }
  std::vector<std::string> keys;
  for (const auto& entry : values) {
    const std::string& key =
        entry.first;  // (a lambda cannot capture a structured binding in clang 14)
    const std::set<std::string>& seen = entry.second;
    const bool everywhere = std::all_of(points.begin(), points.end(), [&](const StoredPoint& p) {
      return p.options.contains(key);
    });
    if (seen.size() > 1 || !everywhere) keys.push_back(key);
  }
  return keys;
}

nlohmann::json result_value(const nlohmann::json& result, const std::string& key) {
  if (!result.is_object()) return nullptr;
  if (key.find('/') == std::string::npos) return result.contains(key) ? result[key] : nullptr;
  try {
    const nlohmann::json::json_pointer pointer("/" + key);
    return result.contains(pointer) ? result[pointer] : nullptr;
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

void export_csv(const Store& store, const std::vector<std::string>& keys, std::ostream& out) {
  const std::vector<StoredPoint> points = stored_points(store);
  const std::vector<std::string> vary = varying_options(points);
  out << "hash,status";
  for (const std::string& k : vary) out << ',' << cell(k);
  for (const std::string& k : keys) out << ',' << cell(k);
  out << ",error\n";
  for (const StoredPoint& p : points) {
    out << p.hash << ',' << p.status;
    for (const std::string& k : vary)
      out << ',' << cell(p.options.contains(k) ? p.options[k] : nlohmann::json());
    for (const std::string& k : keys) out << ',' << cell(result_value(p.result, k));
    out << ',' << cell(p.error) << '\n';
  }
}

void export_jsonl(const Store& store, const std::vector<std::string>& keys, std::ostream& out) {
  for (const StoredPoint& p : stored_points(store)) {
    nlohmann::json line = {{"hash", p.hash}, {"status", p.status}, {"options", p.options}};
    if (keys.empty() || p.result.is_null()) {
      line["result"] = p.result;
    } else {
      nlohmann::json cut = nlohmann::json::object();
      for (const std::string& k : keys) cut[k] = result_value(p.result, k);
      line["result"] = cut;
    }
    if (p.status != "done") line["error"] = p.error;
    out << line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  }
}

std::vector<GroupSummary> summarize_store(const Store& store,
                                          const std::vector<std::string>& group_by,
                                          const std::string& key) {
  std::map<nlohmann::json, std::vector<double>> groups;
  store.for_each(
      [&](const Row& r) {
        const nlohmann::json options = row_options(store, r);
        nlohmann::json group = nlohmann::json::array();
        for (const std::string& g : group_by) {
          if (!options.contains(g)) {
            std::string known;
            for (const auto& [k, v] : options.items()) known += (known.empty() ? "" : ", ") + k;
            throw InputError("--group-by",
                             "'" + g + "' is not an option of the stored points (" + known + ")");
          }
          group.push_back(options[g]);
        }
        const nlohmann::json value = result_value(row_json(store, r, "result", r.result), key);
        if (!value.is_number())
          throw InputError("--key", "'" + key + "' is not a number in the results (row " +
                                        files::shown(r.hash.substr(0, 12)) + " has " +
                                        brief(value) + ")");
        groups[group].push_back(value.get<double>());
      },
      "done");
  std::vector<GroupSummary> out;
  for (const auto& [group, values] : groups) out.push_back({group, summarize(values)});
  return out;
}

}  // namespace restitution::sweep
