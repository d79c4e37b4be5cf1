#pragma once
// The scene schema: every scene key, declared once (scene_schema.cpp).
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "compare/scene.h"

namespace qflow::compare::schema {

bool is_key(const std::string& dotted_path);
std::vector<std::string> keys();

// Reads every applicable key of root into scene (the Scene's member initialisers are the
// defaults), refuses keys that do not apply, checks ranges and the relations between keys,
// and derives the reduced groups; returns the keys it read. A key in `may_not_apply` that does
// not apply is left out instead of refused (parse_scene: a key of a scene file's method table
// that a --set has switched off). Throws SceneError.
std::vector<std::string> resolve(const toml::table& root, Scene& scene, const std::set<std::string>& may_not_apply = {});

// Every applicable key with its value and a comment giving its meaning and units.
std::string to_toml(const Scene& scene);

}  // namespace qflow::compare::schema
