#include "plotting.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "paths.hpp"

namespace restitution::cli {
namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string script_path(const std::string& name) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("RESTITUTION_PLOT_SCRIPT"); env && name == "plot_figures.py")
    return env;
  const fs::path source = fs::path(scripts_source_dir) / name;
  if (fs::exists(source)) return source.string();
  return (fs::path(scripts_installed_dir) / name).string();
}

bool run_script(const std::string& name, const std::vector<std::string>& args) {
  const char* env = std::getenv("RESTITUTION_PYTHON");
  std::string command = shell_quote(env ? env : python_executable);
  // (append, not operator+: GCC 12 warns falsely, -Wrestrict, on " " + std::string)
  command.append(1, ' ').append(shell_quote(script_path(name)));
  for (const std::string& a : args) command.append(1, ' ').append(shell_quote(a));
  const int status = std::system(command.c_str());
  if (status == 0) return true;
  std::fprintf(stderr, "error: figures: `%s` failed (exit %d)\n", command.c_str(),
               WIFEXITED(status) ? WEXITSTATUS(status) : status);
  return false;
}

}  // namespace restitution::cli
