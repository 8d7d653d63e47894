#pragma once
// Figures: the subcommands write data (JSON, CSV), and a script under scripts/ draws it with the
// Python that CMake found (numpy, matplotlib), or $RESTITUTION_PYTHON.
#include <string>
#include <vector>

namespace restitution::cli {

// scripts/<name>: $RESTITUTION_PLOT_SCRIPT for plot_figures.py, else the source tree's, else the
// installed one.
std::string script_path(const std::string& name);

// Runs `python <script> <args...>`; on failure one line on stderr naming the command, and false.
bool run_script(const std::string& name, const std::vector<std::string>& args);

}  // namespace restitution::cli
