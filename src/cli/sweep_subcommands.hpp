#pragma once
// `restitution sweep`'s subcommands on a store, one file each (sweep_<name>.cpp); each returns
// the exit code.
#include <string>
#include <vector>

namespace restitution::cli {

int sweep_status(const std::string& store, const std::string& spec, bool json);
int sweep_export(const std::string& store, const std::string& format, const std::string& keys,
                 const std::string& output, bool force);
int sweep_summary(const std::string& store, const std::string& group_by, const std::string& key,
                  const std::string& format);
int sweep_merge(const std::string& out, const std::vector<std::string>& parts);

// "a,b,c" as its items (empty ones dropped).
inline std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> items;
  std::string item;
  for (char c : text + ",") {
    if (c != ',') {
      item += c;
    } else if (!item.empty()) {
      items.push_back(item);
      item.clear();
    }
  }
  return items;
}

}  // namespace restitution::cli
