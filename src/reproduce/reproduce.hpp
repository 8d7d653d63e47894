#pragma once
// `restitution reproduce`: every quantitative claim of the paper measured again, and the data of
// its eleven figures (plus the soft-wall crossover), computed with the library.
//
// A claim row: id, section, the claim in words, the paper's value, the measured value, a status
// ("agrees", "disagrees" or "not checkable"), the rule the status came from, the command that
// measures it and a note (why, where the measurement and the paper part). The rules are fixed before the numbers are
// seen (below, next to each claim); nothing is tuned to match.
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "restitution/observer.hpp"

namespace restitution {

struct ReproduceSettings {
  // Shown every run (may be null): its keep_going() stops a run, and reproduce() then throws
  // Interrupted (errors.hpp) after the stages it finished were handed to the checkpoint.
  Observer* observer = nullptr;
  bool quick = false;  // smaller sweeps and largest n (the test suite's run); same verdicts
  // Folders searched, in order, for the stored long runs (eq16_asymptote.json); the first that
  // holds it is read.
  std::vector<std::filesystem::path> data_dirs;
  // The stages to run, by key (reproduce_stages()); empty: all. Throws std::invalid_argument for
  // a key that is not a stage.
  std::vector<std::string> stages;
  // Called before each stage: its name, stages done, stages in all.
  std::function<void(const std::string&, int, int)> progress;
};

struct Reproduction;
// Called after each stage with what is done so far, so that a run that is stopped keeps it.
using ReproduceCheckpoint = std::function<void(const Reproduction&, int done, int total)>;

struct Reproduction {
  nlohmann::json claims = nlohmann::json::array();
  // Runs whose result was not final (stopped before the end was proved): their claims rest on
  // unfinished numbers, so the command does not report success.
  std::vector<std::string> not_final;
  std::map<std::string, nlohmann::json> figures;  // "fig01" .. "fig11", "soft_wall_crossover"
};

// The stages' keys, in the order they run: homogeneous, asymptote, nine, fig5, ...
std::vector<std::string> reproduce_stages();

Reproduction reproduce(const ReproduceSettings& settings,
                       const ReproduceCheckpoint& checkpoint = {});

// The rows again with each status recomputed from its "check" and "measured" (a referee's
// edit of a measurement, or the tests', shows what the rule makes of it). Throws
// std::invalid_argument naming the row when a row or its check is malformed.
nlohmann::json rejudge(const nlohmann::json& claims);

// "the paper's claims: N rows: a agree, d disagree, c not checkable; derived here: ...".
std::string tally_line(const nlohmann::json& claims);

// claims.md from the rows; `partial` "k of N" when the run is not complete yet.
std::string claims_markdown(const nlohmann::json& claims, bool quick,
                            const std::string& partial = "");

}  // namespace restitution
