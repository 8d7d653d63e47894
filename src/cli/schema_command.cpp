// `restitution schema`: the fields of each result (name, unit, meaning) as a Markdown table,
// made from the result schema (schema.hpp). README.md's key tables are this output (a test
// compares them).
#include <fmt/core.h>

#include <map>
#include <string>

#include "commands.hpp"
#include "restitution/errors.hpp"
#include "restitution/points.hpp"
#include "restitution/schema.hpp"

namespace restitution::cli {
namespace {

std::string cell(const char* text) {  // a Markdown table cell: '|' escaped
  std::string out;
  for (const char* c = text; *c != '\0'; ++c)
    out += *c == '|' ? std::string("\\|") : std::string(1, *c);
  return out;
}

template <class R>
std::string table() {
  std::string md = "| key | unit | meaning |\n|---|---|---|\n";
  for (const Field<R>& f : fields<R>()) {
    if (f.is_array()) continue;  // arrays go to CSV records and Python, not to JSON
    md += fmt::format("| `{}` | {} | {} |\n", f.name, f.unit, cell(f.doc));
  }
  return md;
}

std::string type_name(const PointField& f) {
  switch (f.type) {
    case FieldType::number:
      return "number";
    case FieldType::count:
      return "whole number";
    case FieldType::flag:
      return "flag";
    case FieldType::list:
      return "list of words";
    case FieldType::text:
      break;
  }
  return f.file ? "file" : "text";
}

std::string default_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return "`" + v.get<std::string>() + "`";
  if (v.is_number_float()) return "`" + format_number(v.get<double>()) + "`";
  return "`" + v.dump() + "`";
}

// A solver's options as the table holds them (points.hpp): the reference page's tables.
std::string options_table(const Solver& s) {
  std::string md =
      "| option | type | default | in the identity | meaning |\n|---|---|---|---|---|\n";
  for (const PointField& f : s.fields) {
    std::string help = s.help(f);
    std::string words;
    for (const std::string& c : f.choices) words += (words.empty() ? "" : ", ") + c;
    if (!words.empty() && help.find(f.choices.front()) == std::string::npos)
      help += " (one of: " + words + ")";
    const char* identity = f.role == FieldRole::run ? "no (run)"
                           : f.since_first          ? "yes"
                                                    : "when not the default";
    md += fmt::format("| `--{}` | {} | {} | {} | {} |\n", f.name, type_name(f),
                      default_cell(f.fallback), identity, cell(help.c_str()));
  }
  return md;
}

class SchemaCommand : public Command {
 public:
  explicit SchemaCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "schema",
        "The JSON keys of a result (name, unit, meaning) as a Markdown table, from the same list\n"
        "that the JSON writer, the text summaries and the Python attributes use.");
    app_->add_option("result", result_,
                     "hard, soft, well, md, perturbative or collide; with --options, a solver")
        ->required();
    app_->add_flag("--options", options_,
                   "The solver's options instead (its field list in the solver table: type, "
                   "default, whether it is part of a sweep point's identity, meaning)");
  }
  CLI::App* app() const override { return app_; }
  void check() const override {}
  int run() override {
    if (options_) {
      fmt::print("{}", options_table(solver(result_)));
      return 0;
    }
    const std::map<std::string, std::string (*)()> tables = {
        {"hard", table<HardWallResult>},
        {"soft", table<SoftWallResult>},
        {"well", table<WellResult>},
        {"md", table<MdResult>},
        {"perturbative", table<PerturbativeResult>},
        {"collide", table<CollideResult>}};
    const auto table = tables.find(result_);
    if (table == tables.end())
      throw InputError(
          "result", "'" + result_ + "' is not one of hard, soft, well, md, perturbative, collide");
    fmt::print("{}", table->second());
    return 0;
  }

 private:
  CLI::App* app_ = nullptr;
  std::string result_;
  bool options_ = false;
};

}  // namespace

std::unique_ptr<Command> make_schema_command(CLI::App& parent) {
  return std::make_unique<SchemaCommand>(parent);
}

}  // namespace restitution::cli
