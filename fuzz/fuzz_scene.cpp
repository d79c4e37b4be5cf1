// libFuzzer target for scene input (scripts/fuzz.sh): bytes go through the path `qflow run`
// takes, parse_scene (TOML, --set overrides, schema validation, derived groups). A SceneError
// is the accepted answer to bad input; anything else escaping, a crash, undefined behaviour or
// a leak is a bug. A scene that is accepted must also survive the round trip through
// `qflow show`: its printed TOML is itself a scene that resolves to the same TOML.
//
// Input layout: TOML text, optionally followed by a line "%%" and then one `key=value`
// assignment a line, applied as --set overrides. The assignments are also applied, on their
// own, to every built-in scene, so the --set path is exercised on valid scenes too.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "compare/scene.h"

namespace {

using qflow::compare::Scene;
using qflow::compare::SceneError;

struct FuzzInput {
  std::string toml;
  std::vector<std::string> overrides;
};

FuzzInput split(std::string_view bytes) {
  FuzzInput input;
  const std::string_view separator = "\n%%\n";
  const std::size_t at = bytes.find(separator);
  input.toml = std::string(bytes.substr(0, at));
  if (at == std::string_view::npos) return input;
  std::string_view rest = bytes.substr(at + separator.size());
  while (!rest.empty()) {
    const std::size_t end = rest.find('\n');
    input.overrides.emplace_back(rest.substr(0, end));
    if (end == std::string_view::npos) break;
    rest.remove_prefix(end + 1);
  }
  return input;
}

// A resolved scene prints as TOML that resolves to the same scene (the `qflow show` contract).
void check_round_trip(const Scene& scene) {
  const std::string shown = scene.to_toml();
  std::string shown_again;
  try {
    shown_again = qflow::compare::parse_scene(shown, scene.name).to_toml();
  } catch (const SceneError& error) {
    std::fprintf(stderr, "the shown scene is refused: %s\n--- shown:\n%s\n", error.what(), shown.c_str());
    std::abort();
  }
  if (shown_again != shown) {
    std::fprintf(stderr, "the shown scene does not read back as itself\n--- shown:\n%s\n--- again:\n%s\n",
                 shown.c_str(), shown_again.c_str());
    std::abort();
  }
}

void parse_and_check(const std::string& toml, const std::string& name, const std::vector<std::string>& overrides) {
  try {
    check_round_trip(qflow::compare::parse_scene(toml, name, overrides));
  } catch (const SceneError&) {
    // bad input, refused with a message: the accepted outcome
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const FuzzInput input = split(std::string_view(reinterpret_cast<const char*>(data), size));
  parse_and_check(input.toml, "fuzz", input.overrides);
  if (!input.overrides.empty()) {
    for (const auto& builtin : qflow::compare::builtin_scenes()) parse_and_check(builtin.text, builtin.name, input.overrides);
  }
  return 0;
}
