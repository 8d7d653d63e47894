// `restitution sweep merge`: task stores (Slurm array tasks) into one.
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

int sweep_merge(const std::string& merge_out, const std::vector<std::string>& merge_parts) {
  // Every part a store file (a FIFO or a device refused before SQLite opens it), none the
  // output itself (by any name): merging a store into itself would wait on its own lock.
  for (const std::string& part : merge_parts) {
    files::require_regular(part, "parts", true);
    if (files::same_file(part, merge_out))
      throw InputError("parts", files::shown(part) + " is the merged store itself (" +
                                    files::shown(merge_out) + ")");
  }
  sweep::Store out(merge_out, false, "out");
  out.lock();
  std::optional<std::string> spec;
  bool same_spec = true;
  std::size_t added = 0;
  for (const std::string& part : merge_parts) {
    added += out.merge_from(part);
    const sweep::Store p(part, true, "parts");
    const auto s = p.meta("spec");
    if (!spec) {
      spec = s;
    } else if (s != spec) {
      same_spec = false;
    }
  }
  if (spec && same_spec) {
    out.set_meta("spec", *spec);
    for (const sweep::Store p(merge_parts.front(), true, "parts");
         const char* key : {"solver", "version", "provenance"}) {
      if (const auto v = p.meta(key)) out.set_meta(key, *v);
    }
  } else if (!same_spec) {
    std::fprintf(stderr,
                 "warning: the parts were run with different specs; the merged store "
                 "records none (sweep status --spec SPEC compares with one)\n");
  }
  out.set_meta("task", "0 of 1");
  fmt::print(
      "merged {} stores into {}: {} rows new or replacing failures; {} rows ({} done, "
      "{} failed)\n",
      merge_parts.size(), merge_out, added, out.count(), out.count("done"), out.count("failed"));
  return 0;
}

}  // namespace restitution::cli
