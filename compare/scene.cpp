// Scene loading: TOML text -> overrides -> schema-driven validation -> typed Scene.
#include "compare/scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "compare/method.h"
#include "compare/scene_schema.h"

namespace qflow::compare {

namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

}  // namespace

HeadedAssignments parse_headed_assignments(const std::string& text) {
  HeadedAssignments parsed;
  std::size_t start = 0;
  for (bool first = true;; first = false) {
    const std::size_t end = text.find(';', start);
    const std::string part = trimmed(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (first) {
      parsed.head = part;
    } else if (!part.empty()) {
      // "key = value" as `--set key=value` takes it.
      const auto equals = part.find('=');
      parsed.assignments.push_back(equals == std::string::npos
                                       ? part
                                       : trimmed(part.substr(0, equals)) + "=" + trimmed(part.substr(equals + 1)));
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return parsed;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

namespace {

std::string nearest_key(const std::string& key) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& candidate : scene_keys()) {
    // Compare both the whole dotted path and its last part, so "polymer.dumbels" and
    // "dumbbells" at the top level both find "polymer.dumbbells".
    const std::string leaf = candidate.substr(candidate.rfind('.') + 1);
    std::size_t d = std::min(edit_distance(key, candidate), edit_distance(key, leaf) + 1);
    if (candidate.rfind(key, 0) == 0) d = std::min<std::size_t>(d, 1);  // a truncated key
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

// Inserts value at a dotted path, creating the tables on the way.
void insert_at_path(toml::table& root, const std::string& path, toml::node&& value) {
  toml::table* table = &root;
  std::size_t start = 0;
  for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
    const std::string part = path.substr(start, dot - start);
    if (part.empty()) throw SceneError("--set " + path + ": empty part in the dotted key");
    auto* node = table->get(part);
    if (node == nullptr) {
      table->insert(part, toml::table{});
      node = table->get(part);
    }
    table = node->as_table();
    if (table == nullptr) {
      throw SceneError("--set " + path + ": '" + part + "' is a value, not a table of keys");
    }
    start = dot + 1;
  }
  const std::string leaf = path.substr(start);
  if (leaf.empty()) throw SceneError("--set " + path + ": the key ends with a dot");
  table->insert_or_assign(leaf, std::move(value));
}

// Whether text is a string TOML can hold (UTF-8): printed as a TOML string and read back, it
// is itself. Bytes that are not UTF-8 print as other characters, so `qflow show` would show
// a scene other than the one run.
bool is_toml_text(const std::string& text) {
  std::ostringstream quoted;
  quoted << toml::value<std::string>(text);
  try {
    return toml::parse("value = " + quoted.str())["value"].value<std::string>() == text;
  } catch (const toml::parse_error&) {
    return false;
  }
}

// `--set key=value`: the value is parsed as TOML (numbers, booleans, "strings", [arrays]);
// a bare word that is not TOML is taken as a string, so --set polymer.spring=fene works.
void apply_override(toml::table& root, const std::string& assignment) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw SceneError("--set '" + assignment + "': expected key=value, e.g. --set flow.shear_rate=0.5");
  }
  const std::string key = assignment.substr(0, equals);
  const std::string text = assignment.substr(equals + 1);
  try {
    toml::table parsed = toml::parse("value = " + text);
    insert_at_path(root, key, std::move(*parsed.get("value")));
  } catch (const toml::parse_error&) {
    if (!is_toml_text(text)) {
      throw SceneError("--set '" + key + "=...': the value must be TOML, or a bare word of UTF-8 text");
    }
    insert_at_path(root, key, toml::value<std::string>(text));
  }
}

// Every leaf key of a TOML table, as dotted paths.
void collect_leaves(const toml::table& table, const std::string& prefix,
                    std::vector<std::string>& leaves) {
  for (const auto& [key, node] : table) {
    // A quoted key holding a dot ("time.steps" = 7) is no scene key: quoted again in its path,
    // it is refused as unknown instead of passing for time.steps and then being ignored.
    std::string name(key.str());
    if (name.find('.') != std::string::npos) name = '"' + name + '"';
    const std::string path = prefix.empty() ? name : prefix + "." + name;
    if (const auto* sub = node.as_table(); sub != nullptr && !schema::is_key(path)) {
      collect_leaves(*sub, path, leaves);
    } else {
      leaves.push_back(path);
    }
  }
}

void reject_unknown_keys(const toml::table& root) {
  std::vector<std::string> leaves;
  collect_leaves(root, "", leaves);
  for (const auto& key : leaves) {
    if (!schema::is_key(key)) {
      throw SceneError("unknown scene key '" + key + "': did you mean '" + nearest_key(key) +
                       "'? (`qflow show homogeneous-shear` lists every key)");
    }
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError("cannot read scene file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// TOML text that parses to an empty table (malformed text is left to parse_scene's message).
bool sets_no_key(const std::string& text) {
  try {
    return toml::parse(text).empty();
  } catch (const toml::parse_error&) {
    return false;
  }
}

// A key of a method's own table: [sph] (the method's name) or [compare.METHOD].
bool is_method_key(const std::string& path) {
  for (const MethodInfo& method : registered_methods())
    if (path.rfind(method.name + ".", 0) == 0 || path.rfind("compare." + method.name + ".", 0) == 0) return true;
  return false;
}

// The keys of a scene file's method tables that apply in it and that the overrides do not
// set: an override that drops the method (from compare.methods, or method) or changes one of
// its choices (sph.pressure) leaves them in the file, and they are then left out rather than
// refused. Any other key a --set switches off is still refused (a Green-Kubo window with FENE
// springs is a mistake to report). Empty without overrides, or when the file alone is not a
// valid scene (every key is then checked as given).
std::set<std::string> keys_overrides_may_switch_off(const toml::table& file, const std::vector<std::string>& overrides) {
  if (overrides.empty()) return {};
  std::set<std::string> keys;
  try {
    Scene alone;
    for (const std::string& key : schema::resolve(file, alone))
      if (is_method_key(key)) keys.insert(key);
  } catch (const SceneError&) {
    return {};
  }
  for (const std::string& assignment : overrides) keys.erase(assignment.substr(0, assignment.find('=')));
  return keys;
}

}  // namespace

std::vector<std::string> scene_keys() { return schema::keys(); }

Scene parse_scene(const std::string& toml_text, const std::string& name,
                  const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, name);
  } catch (const toml::parse_error& error) {
    std::ostringstream message;
    message << "malformed TOML in scene '" << name << "' at line " << error.source().begin.line
            << ", column " << error.source().begin.column << ": " << error.description();
    throw SceneError(message.str());
  }
  const std::set<std::string> switched_off = keys_overrides_may_switch_off(root, overrides);
  for (const auto& assignment : overrides) apply_override(root, assignment);
  reject_unknown_keys(root);
  Scene scene;
  scene.name = name;
  schema::resolve(root, scene, switched_off);
  return scene;
}

Scene load_scene(const std::string& path_or_name, const std::vector<std::string>& overrides) {
  for (const auto& builtin : builtin_scenes()) {
    if (builtin.name == path_or_name) return parse_scene(builtin.text, builtin.name, overrides);
  }
  const std::filesystem::path path(path_or_name);
  if (path.extension() != ".toml") {
    std::string names;
    for (const auto& builtin : builtin_scenes()) names += (names.empty() ? "" : ", ") + builtin.name;
    throw SceneError("'" + path_or_name + "' is neither a built-in scene (" + names +
                     ") nor a .toml file");
  }
  if (!std::filesystem::exists(path)) throw SceneError("scene file '" + path_or_name + "' does not exist");
  const std::string text = read_file(path_or_name);
  if (sets_no_key(text)) {  // an empty file, or one of comments alone: a mistake, not a scene of defaults
    throw SceneError("scene file '" + path_or_name + "' sets no key: a scene names at least its method and what "
                     "it models (`qflow show homogeneous-shear` prints a complete one)");
  }
  return parse_scene(text, path.stem().string(), overrides);
}

// ---- Derived quantities ----------------------------------------------------------------------

std::vector<double> Scene::velocity_gradient() const {
  const int d = dimension;
  std::vector<double> gradient(d * d, 0.0);
  switch (flow.type) {
    case FlowType::rest: break;
    case FlowType::shear: gradient[1 * d + 0] = flow.shear_rate; break;  // d_y v_x
    case FlowType::elongation:
      gradient[0 * d + 0] = flow.elongation_rate;   // d_x v_x
      gradient[1 * d + 1] = -flow.elongation_rate;  // d_y v_y
      break;
    case FlowType::gradient: gradient = flow.velocity_gradient; break;
    case FlowType::startup_couette: break;  // not homogeneous: the grid methods solve for it
  }
  return gradient;
}

double Scene::weissenberg() const {
  switch (flow.type) {
    case FlowType::shear: return flow.shear_rate;
    case FlowType::elongation: return flow.elongation_rate;
    case FlowType::rest: return 0.0;
    case FlowType::startup_couette: return couette.weissenberg;
    case FlowType::gradient: {
      double norm2 = 0.0;  // lambda_H |grad v| (Frobenius): the shear rate for simple shear
      for (double g : flow.velocity_gradient) norm2 += g * g;
      return std::sqrt(norm2);
    }
  }
  return 0.0;
}

polymer::Spring Scene::spring() const {
  switch (polymer.spring) {
    case polymer::SpringLaw::fene: return polymer::Spring::fene(polymer.fene_b);
    case polymer::SpringLaw::cohen: return polymer::Spring::cohen(polymer.cohen_b);
    case polymer::SpringLaw::hookean: break;
  }
  return polymer::Spring::hookean();
}

polymer::Integrator Scene::integrator() const {
  return polymer.integrator.value_or(polymer::default_integrator(polymer.spring));
}

std::string Scene::to_toml() const { return schema::to_toml(*this); }

}  // namespace qflow::compare
