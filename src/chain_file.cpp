#include "restitution/chain_file.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "restitution/errors.hpp"

namespace restitution {
namespace {

std::vector<double> number_array(const nlohmann::json& doc, const char* field) {
  const nlohmann::json& value = doc.at(field);
  if (!value.is_array()) throw InputError(field, "must be an array of numbers");
  std::vector<double> out;
  out.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_number()) {
      throw InputError(std::string(field) + "[" + std::to_string(i) + "]",
                       "must be a number, got " + value[i].dump());
    }
    out.push_back(value[i].get<double>());
  }
  return out;
}

}  // namespace

Chain chain_from_json(const std::string& text, const std::string& source) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    const auto tag = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] " tag
    throw InputError(source,
                     "malformed JSON: " + (tag == std::string::npos ? what : what.substr(tag + 2)));
  }
  if (!doc.is_object()) throw InputError(source, "must be a JSON object with a \"springs\" array");
  for (const auto& item : doc.items()) {
    if (item.key() != "springs" && item.key() != "masses" && item.key() != "spacing" &&
        item.key() != "name") {
      throw InputError(item.key(),
                       "unknown field in " + source + " (expected springs, masses, spacing, name)");
    }
  }
  if (!doc.contains("springs")) throw InputError("springs", "missing in " + source);
  Chain chain;
  chain.springs = number_array(doc, "springs");
  if (doc.contains("masses")) {
    chain.masses = number_array(doc, "masses");
    if (chain.masses.size() != chain.springs.size() + 1) {
      throw InputError("masses",
                       "has " + std::to_string(chain.masses.size()) + " entries, expected " +
                           std::to_string(chain.springs.size() + 1) + " (one more than springs)");
    }
  } else {
    chain.masses.assign(chain.springs.size() + 1, 1.0);
  }
  if (doc.contains("spacing")) {
    if (!doc["spacing"].is_number()) throw InputError("spacing", "must be a number");
    chain.spacing = doc["spacing"].get<double>();
  }
  chain.name =
      doc.contains("name") && doc["name"].is_string() ? doc["name"].get<std::string>() : source;
  validate(chain);
  return chain;
}

Chain chain_from_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("--chain", "cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return chain_from_json(text.str(), path.filename().string());
}

}  // namespace restitution
