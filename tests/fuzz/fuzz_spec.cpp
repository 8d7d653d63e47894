// libFuzzer harness: sweep specs (src/sweep/spec.hpp). The first byte chooses the format ('j':
// JSON, anything else: TOML), the rest is the spec's text; a parsed spec is asked for its size
// and a few of its points, as a sweep's plan would. InputError with a one-line message is the
// only acceptable failure; anything else (a crash, another exception, a sanitizer
// report, a hang, a huge allocation) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "restitution/errors.hpp"
#include "sweep/spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool is_json = data[0] == 'j';
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const restitution::sweep::Spec spec = restitution::sweep::parse_spec(text, is_json);
    const std::size_t points = spec.size();
    for (const std::size_t i : {std::size_t{0}, std::size_t{1}, points / 2, points - 1}) {
      // (What a sweep does with a point: its canonical text.)
      if (i < points) spec.point(i).dump();
    }
    spec.as_given.dump();
  } catch (const restitution::InputError& e) {
    const std::string what = e.what();
    // (The field is the spec's key as given, which may be empty.)
    if (what.find('\n') != std::string::npos || what.size() > 2000)
      std::abort();  // an error a user could not read
  }
  return 0;
}
