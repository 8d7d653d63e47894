#pragma once
// The library's scan (src/run/scan.hpp) under the CLI's namespace, for the subcommands that run
// their scan's loop themselves.
#include "run/scan.hpp"

namespace restitution::cli {

using run::parse_scan;
using run::Scan;

}  // namespace restitution::cli
