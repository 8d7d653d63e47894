// libFuzzer harness: the chain-file parser (chain_file.hpp) on any bytes. It must return a valid
// chain or throw InputError with a one-line message naming a field; anything else (a crash, a
// hang, another exception, a sanitizer report) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "restitution/chain_file.hpp"
#include "restitution/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const restitution::Chain chain = restitution::chain_from_json(text, "fuzz.json");
    restitution::validate(chain);  // what it returns is a usable chain
  } catch (const restitution::InputError& e) {
    const std::string what = e.what();
    if (e.field().empty() || what.find('\n') != std::string::npos || what.size() > 2000) {
      std::abort();  // an error a user could not read
    }
  }
  return 0;
}
