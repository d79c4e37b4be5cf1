// Scene input the fuzz target (fuzz/fuzz_scene.cpp) and review turned up: each was accepted
// and then misread; each is now refused with a message naming the key.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "compare/scene.h"

using namespace qflow::compare;

namespace {

std::string refusal(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "inline", overrides);
  } catch (const SceneError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

// A quoted key holding a dot is one key named "time.steps", not time.steps in [time]: it
// used to pass the unknown-key check and then be ignored.
TEST(SceneInput, QuotedDottedKeyIsUnknown) {
  const std::string message = refusal("\"time.steps\" = 7\n");
  EXPECT_NE(message.find("unknown scene key '\"time.steps\"'"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'time.steps'"), std::string::npos) << message;
  EXPECT_NE(refusal("[polymer]\n\"spring.law\" = \"fene\"\n").find("polymer.\"spring.law\""), std::string::npos);
  EXPECT_EQ(refusal("[time]\nsteps = 7000\n"), "");  // the same key, written plainly
}

// A --set value that is neither TOML nor valid UTF-8 text used to be stored as a string that
// `qflow show` then printed as a scene that does not parse.
TEST(SceneInput, SetValueMustBeTomlOrText) {
  const std::string message = refusal("", {"description=\xff\xfe"});
  EXPECT_NE(message.find("--set 'description=...'"), std::string::npos) << message;
  EXPECT_NE(message.find("UTF-8"), std::string::npos) << message;
  // A bare word that is text is still taken as a string, and shows as a scene that reads back.
  const Scene scene = parse_scene("", "inline", {"description=start-up \xc3\xa9lan"});
  EXPECT_EQ(scene.description, "start-up \xc3\xa9lan");
  EXPECT_EQ(parse_scene(scene.to_toml(), "inline").to_toml(), scene.to_toml());
}
