// libFuzzer harness: the command line's option parsing and checks (src/cli/app.hpp, check_only:
// parse and check every option, run nothing). The input is split into arguments at newlines.
// Any exit code but 0 (accepted) and 2 (one-line error) is a finding, as is any crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "app.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words{"restitution"};
  std::string word;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      words.push_back(word);
      word.clear();
    } else if (data[i] != '\0') {
      word += static_cast<char>(data[i]);
    }
  }
  if (!word.empty()) words.push_back(word);
  if (words.size() > 64) return 0;
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  argv.push_back(nullptr);
  const int code =
      restitution::cli::run(static_cast<int>(words.size()), argv.data(), /*check_only=*/true);
  if (code != 0 && code != 2) std::abort();
  return 0;
}
