#pragma once
// The scene schema: every scene key, declared once (scene_schema.cpp).
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "compare/scene.h"

namespace qflow::compare::schema {

bool is_key(const std::string& dotted_path);
std::vector<std::string> keys();

// Reads every applicable key of root into scene (the Scene's member initialisers are the
// defaults), refuses keys that do not apply, checks ranges and the relations between keys,
// and derives the reduced groups. Throws SceneError.
void resolve(const toml::table& root, Scene& scene);

// Every applicable key with its value and a comment giving its meaning and units.
std::string to_toml(const Scene& scene);

}  // namespace qflow::compare::schema
