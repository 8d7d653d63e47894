#pragma once
// What every solver's point shares: the chain's fields (a preset or a chain file, the spectrum
// solver), the thermal initial state's, the record fields, and the keys every JSON result
// carries. Field names are the CLI's long options without "--".
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/checkpoint.hpp"
#include "restitution/points.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::run {

// The JSON layout's version: 1 is the first with schema_version, params and provenance.
inline constexpr int json_schema_version = 1;

// A physics field of each type: a number in its range (each end open or closed), a whole number
// in [lo, hi], a word (one of `choices` when they are given).
PointField number_field(std::string name, double fallback, double lo, double hi, bool lo_closed,
                        bool hi_closed);
PointField count_field(std::string name, std::uint64_t fallback, double lo = 0, double hi = 1.9e19);
PointField word_field(std::string name, nlohmann::json fallback, std::vector<std::string> choices);

// preset, n, k, ratio, seed, spread, mass-spread, chain, solver (physics) and threads (run).
std::vector<PointField> chain_fields();
// The preset options only one preset uses, and a chain file excluding them all.
void check_chain(const PointOptions& p);
// The chain the fields describe (a preset, or the chain file): InputError naming the field.
Chain build_chain(const PointOptions& p);
SpectrumSolver spectrum_solver_of(const PointOptions& p);

// The preset field that made a chain's springs or masses, for an error the library reports on
// the chain as a whole ("springs", "masses"; "other_springs", "other_masses" for collide's chain
// B): "k", "ratio", "spread", "mass-spread" or their other-* forms. Empty for any other field,
// and for a chain from a file, where the field is the file's own key.
std::string preset_field(const PointOptions& p, const std::string& field);

// The SHA-256 of the canonical JSON of the chain a file holds (masses, springs, spacing, name),
// not of its bytes: editing the chain makes new state points, reformatting the file does not.
// Read once per version of the file. InputError naming `key` when the file is not a chain.
std::string chain_file_digest(const std::string& key, const std::string& path);

// initial, temperature, thermal-seed, samples (physics).
std::vector<PointField> thermal_fields();
// temperature, thermal-seed and samples need initial thermal, which needs a temperature.
void check_thermal(const PointOptions& p);
inline bool thermal(const PointOptions& p) {
  return p.text("initial") == "thermal";
}
inline bool sampling(const PointOptions& p) {
  return thermal(p) && p.count("samples") > 1;
}
// The keys a thermal result adds to a run's JSON.
nlohmann::json thermal_json(const PointOptions& p);

// A run field: record (its words), out, force, record-dt and the like.
PointField run_field(std::string name, FieldType type, nlohmann::json fallback,
                     std::vector<std::string> choices = {});

// The field of that name in a field list (std::logic_error when there is none).
PointField& field_named(std::vector<PointField>& fields, const std::string& name);
// Sets a field's description (and its help section when `group` is not empty).
void describe(std::vector<PointField>& fields, const std::string& name, std::string help,
              std::string group = "");

// The units block of a JSON result; `velocity` is v_c in the input units (a/t0).
nlohmann::json units_json(double velocity = 1.0);
// The keys every JSON result carries besides its result's fields: schema_version, params (every
// field with its value, numbers with integral values as integers, threads resolved), chain,
// velocity, version, units. (provenance and peak_memory_mb are the front end's.)
nlohmann::json metadata(const PointOptions& p, const Chain& chain, double velocity);

// A resumed run's `params` from its checkpoint, over the point's (which would show the
// defaults): n, velocity, the spectrum solver, max-impacts; the chain's other options (preset, k,
// ratio, seed, spread, mass-spread, chain) are null, the checkpoint holds the chain itself (the
// result's `chain` names it). The caller adds its solver's own options.
nlohmann::json resumed_params(const CheckpointInfo& info);

// Seconds since construction.
class Stopwatch {
 public:
  double seconds() const;

 private:
  double start_ = now();
  static double now();
};

}  // namespace restitution::run
