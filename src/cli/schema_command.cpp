// `restitution schema`: the fields of each result (name, unit, meaning) as a Markdown table,
// made from the result schema (schema.hpp). README.md's key tables are this output (a test
// compares them).
#include <fmt/core.h>

#include <map>
#include <string>

#include "commands.hpp"
#include "restitution/errors.hpp"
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

class SchemaCommand : public Command {
 public:
  explicit SchemaCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "schema",
        "The JSON keys of a result (name, unit, meaning) as a Markdown table, from the same list\n"
        "that the JSON writer, the text summaries and the Python attributes use.");
    app_->add_option("result", result_, "hard, soft, well, md, perturbative or collide")
        ->required()
        ->check(CLI::IsMember({"hard", "soft", "well", "md", "perturbative", "collide"}));
  }
  CLI::App* app() const override { return app_; }
  void check() const override {}
  int run() override {
    const std::map<std::string, std::string (*)()> tables = {
        {"hard", table<HardWallResult>},
        {"soft", table<SoftWallResult>},
        {"well", table<WellResult>},
        {"md", table<MdResult>},
        {"perturbative", table<PerturbativeResult>},
        {"collide", table<CollideResult>}};
    fmt::print("{}", tables.at(result_)());
    return 0;
  }

 private:
  CLI::App* app_ = nullptr;
  std::string result_;
};

}  // namespace

std::unique_ptr<Command> make_schema_command(CLI::App& parent) {
  return std::make_unique<SchemaCommand>(parent);
}

}  // namespace restitution::cli
