// `restitution sweep export`: every row of a store as CSV or JSON Lines.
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

int sweep_export(const std::string& export_store, const std::string& format,
                 const std::string& keys_text, const std::string& output, bool force) {
  // (The store is noted as an input when opened: --output can never name it.)
  const sweep::Store store(export_store, true, "store");
  std::vector<std::string> keys = split(keys_text);
  if (keys.empty() && format == "csv") keys = {"eta", "collisions", "stop_reason"};
  const auto write = [&](std::ostream& out) {
    if (format == "csv") {
      sweep::export_csv(store, keys, out);
    } else {
      sweep::export_jsonl(store, keys, out);
    }
  };
  if (!output.empty()) {
    files::AtomicFile file(
        output, {"--output", format == "csv" ? "CSV export" : "JSONL export", force, nullptr});
    write(file.out());
    file.commit();  // every write checked: a full disk is one line, the old file kept
    return 0;
  }
  write(std::cout);
  std::cout.flush();
  if (!std::cout) {
    std::cout.clear();
    throw files::OutputError("stdout", "cannot write the export");
  }
  files::flush_stdout();
  return 0;
}

}  // namespace restitution::cli
