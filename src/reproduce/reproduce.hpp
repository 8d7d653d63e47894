#pragma once
// `restitution reproduce`: every quantitative claim of the paper measured again, and the data of
// its eleven figures (plus the soft-wall crossover), computed with the library.
//
// A claim row: id, section, the claim in words, the paper's value, the measured value, a status
// ("agrees", "disagrees" or "not checkable"), the rule the status came from, the command that
// measures it and a note (why, where we disagree). The rules are fixed before the numbers are
// seen (below, next to each claim); nothing is tuned to match.
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace restitution {

struct ReproduceSettings {
  bool quick = false;  // smaller sweeps and largest n (the test suite's run)
  // Called before each stage: its name, stages done, stages in all.
  std::function<void(const std::string&, int, int)> progress;
};

struct Reproduction;
// Called after each stage with what is done so far, so that a run that is stopped keeps it.
using ReproduceCheckpoint = std::function<void(const Reproduction&, int done, int total)>;

struct Reproduction {
  nlohmann::json claims = nlohmann::json::array();
  std::map<std::string, nlohmann::json> figures;  // "fig01" .. "fig11", "soft_wall_crossover"
};

Reproduction reproduce(const ReproduceSettings& settings,
                       const ReproduceCheckpoint& checkpoint = {});

// claims.md from the rows.
// claims.md from the rows; `stages` "k of N" when the run is not complete yet.
std::string claims_markdown(const nlohmann::json& claims, bool quick,
                            const std::string& partial = "");

}  // namespace restitution
