#pragma once
// The kinds of scene key (compare/scene_schema.cpp declares every key with them): what a key is
// (its dotted path, meaning, condition, reader and printer), the ranges and conditions it is
// checked against, and one builder per kind of value (a number, a count, a boolean, a choice,
// text, a list of numbers, counts, text or methods), each refusing a wrong value with a
// message naming the key, the value and what is allowed.
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "compare/method.h"
#include "compare/scene.h"

namespace qflow::compare::schema {

inline constexpr double infinity = std::numeric_limits<double>::infinity();

struct Range {
  double min = -infinity, max = infinity;
  bool min_open = false, max_open = false;

  bool contains(double x) const {
    if (!std::isfinite(x)) return false;
    if (min_open ? !(x > min) : !(x >= min)) return false;
    if (max_open ? !(x < max) : !(x <= max)) return false;
    return true;
  }
  std::string describe() const {
    std::ostringstream text;
    if (std::isfinite(min)) text << (min_open ? "> " : ">= ") << min;
    if (std::isfinite(min) && std::isfinite(max)) text << " and ";
    if (std::isfinite(max)) text << (max_open ? "< " : "<= ") << max;
    if (!std::isfinite(min) && !std::isfinite(max)) text << "finite";
    return text.str();
  }
};

inline Range positive() { return {0.0, infinity, true, false}; }
inline Range non_negative() { return {0.0, infinity, false, false}; }
inline Range any_finite() { return {}; }

struct Key {
  std::string path;
  std::string help;                              // meaning and units
  std::string condition;                         // when it applies, for messages ("" = always)
  std::function<bool(const Scene&)> applies;     // empty = always
  std::function<void(const toml::node&, Scene&)> read;
  std::function<std::string(const Scene&)> print;  // the value as TOML
  // A default that depends on keys resolved before this one (empty: the Scene initialiser).
  std::function<void(Scene&)> default_from_earlier_keys = {};
};

[[noreturn]] inline void refuse(const std::string& path, const toml::node& node, const std::string& allowed) {
  std::ostringstream text;
  node.visit([&](const auto& value) { text << value; });
  throw SceneError("scene key '" + path + "' = " + text.str() + ": " + allowed);
}

inline std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

// The shortest text that reads back as the same double, in TOML float syntax.
inline std::string format_double(double x) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
  std::string text(buffer, end);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // 3 -> 3.0, keep it a float
  return text;
}

inline double read_real(const std::string& path, const toml::node& node, Range range) {
  std::optional<double> value;
  if (auto v = node.as_floating_point()) value = v->get();
  if (auto v = node.as_integer()) value = static_cast<double>(v->get());
  if (!value) refuse(path, node, "must be a number (" + range.describe() + "), not " + type_name(node));
  if (!range.contains(*value)) refuse(path, node, "must be " + range.describe());
  return *value;
}

inline std::uint64_t read_count(const std::string& path, const toml::node& node, std::uint64_t min,
                         std::uint64_t max) {
  const auto* v = node.as_integer();
  const std::string allowed = "must be a whole number from " + std::to_string(min) + " to " +
                              std::to_string(max);
  if (v == nullptr) refuse(path, node, allowed + ", not " + type_name(node));
  if (v->get() < 0 || static_cast<std::uint64_t>(v->get()) < min ||
      static_cast<std::uint64_t>(v->get()) > max) {
    refuse(path, node, allowed);
  }
  return static_cast<std::uint64_t>(v->get());
}

template <class E>
using Choices = std::vector<std::pair<std::string, E>>;

template <class E>
std::string describe_choices(const Choices<E>& choices) {
  std::string text = "one of";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    text += (i == 0 ? " \"" : ", \"") + choices[i].first + "\"";
  }
  return text;
}

template <class E>
E read_choice(const std::string& path, const toml::node& node, const Choices<E>& choices) {
  const auto* v = node.as_string();
  if (v == nullptr) refuse(path, node, "must be " + describe_choices(choices) + ", not " + type_name(node));
  for (const auto& [name, value] : choices)
    if (name == v->get()) return value;
  refuse(path, node, "must be " + describe_choices(choices));
}

template <class E>
std::string choice_name(const Choices<E>& choices, E value) {
  for (const auto& [name, v] : choices)
    if (v == value) return "\"" + name + "\"";
  return "\"?\"";
}

inline const toml::array& read_array(const std::string& path, const toml::node& node) {
  const auto* array = node.as_array();
  if (array == nullptr) refuse(path, node, "must be an array, not " + type_name(node));
  return *array;
}

// ---- Builders: one per kind of value ---------------------------------------------------------

using Condition = std::pair<std::string, std::function<bool(const Scene&)>>;
inline const Condition always{"", {}};

template <class Access>
Key real_key(std::string path, std::string help, Access access, Range range,
             Condition when = always) {
  return {path, help, when.first, when.second,
          [=](const toml::node& node, Scene& s) { access(s) = read_real(path, node, range); },
          [=](const Scene& s) { return format_double(access(const_cast<Scene&>(s))); }};
}

template <class Access>
Key count_key(std::string path, std::string help, Access access, std::uint64_t min,
              std::uint64_t max, Condition when = always) {
  return {path, help, when.first, when.second,
          [=](const toml::node& node, Scene& s) {
            access(s) = static_cast<std::remove_reference_t<decltype(access(s))>>(
                read_count(path, node, min, max));
          },
          [=](const Scene& s) { return std::to_string(access(const_cast<Scene&>(s))); }};
}

template <class Access>
Key bool_key(std::string path, std::string help, Access access, Condition when = always) {
  return {path, help, when.first, when.second,
          [=](const toml::node& node, Scene& s) {
            const auto* v = node.as_boolean();
            if (v == nullptr) refuse(path, node, "must be true or false, not " + type_name(node));
            access(s) = v->get();
          },
          [=](const Scene& s) { return std::string(access(const_cast<Scene&>(s)) ? "true" : "false"); }};
}

template <class E, class Access>
Key choice_key(std::string path, std::string help, Access access, Choices<E> choices,
               Condition when = always) {
  help += " (" + describe_choices(choices) + ")";
  return {path, help, when.first, when.second,
          [=](const toml::node& node, Scene& s) { access(s) = read_choice(path, node, choices); },
          [=](const Scene& s) { return choice_name(choices, access(const_cast<Scene&>(s))); }};
}

template <class Access>
Key text_key(std::string path, std::string help, Access access) {
  return {path, help, "", {},
          [=](const toml::node& node, Scene& s) {
            const auto* v = node.as_string();
            if (v == nullptr) refuse(path, node, "must be a string, not " + type_name(node));
            access(s) = v->get();
          },
          [=](const Scene& s) {
            std::ostringstream text;
            text << toml::value<std::string>(access(const_cast<Scene&>(s)));
            return text.str();
          }};
}

template <class Access>
Key text_list_key(std::string path, std::string help, Access access, Condition when = always) {
  return {path, help, when.first, when.second,
          [=](const toml::node& node, Scene& s) {
            std::vector<std::string> values;
            for (const auto& element : read_array(path, node)) {
              const auto* v = element.as_string();
              if (v == nullptr) refuse(path, element, "must be a list of strings, not of " + type_name(element));
              values.push_back(v->get());
            }
            access(s) = values;
          },
          [=](const Scene& s) {
            std::string text = "[";
            for (const auto& value : access(const_cast<Scene&>(s))) {
              std::ostringstream quoted;
              quoted << toml::value<std::string>(value);
              text += (text.size() > 1 ? ", " : "") + quoted.str();
            }
            return text + "]";
          }};
}

template <class Access>
Key real_list_key(std::string path, std::string help, Access access, Range range,
                  Condition when = always) {
  return {path, help, when.first, when.second,
          [=](const toml::node& node, Scene& s) {
            std::vector<double> values;
            for (const auto& element : read_array(path, node)) values.push_back(read_real(path, element, range));
            access(s) = values;
          },
          [=](const Scene& s) {
            std::string text = "[";
            for (double x : access(const_cast<Scene&>(s))) text += (text.size() > 1 ? ", " : "") + format_double(x);
            return text + "]";
          }};
}

template <class Access>
Key count_list_key(std::string path, std::string help, Access access, std::uint64_t min,
                   std::uint64_t max, Condition when = always) {
  return {path, help, when.first, when.second,
          [=](const toml::node& node, Scene& s) {
            std::vector<std::uint64_t> values;
            for (const auto& element : read_array(path, node)) values.push_back(read_count(path, element, min, max));
            access(s) = values;
          },
          [=](const Scene& s) {
            std::string text = "[";
            for (auto x : access(const_cast<Scene&>(s))) text += (text.size() > 1 ? ", " : "") + std::to_string(x);
            return text + "]";
          }};
}

inline Choices<std::string> method_choices() {
  Choices<std::string> choices;
  for (const auto& method : registered_methods()) choices.emplace_back(method.name, method.name);
  return choices;
}

// The method keys look their choices up when they are read, so that a method registered after
// the key table was built (register_method) is a choice too; their help lists the methods
// registered when it was built.
template <class Access>
Key method_key(std::string path, std::string help, Access access) {
  help += " (" + describe_choices(method_choices()) + ")";
  return {path, help, "", {},
          [=](const toml::node& node, Scene& s) { access(s) = read_choice(path, node, method_choices()); },
          [=](const Scene& s) { return "\"" + access(const_cast<Scene&>(s)) + "\""; }};
}

template <class Access>
Key method_list_key(std::string path, std::string help, Access access) {
  help += " (" + describe_choices(method_choices()) + ")";
  return {path, help, "", {},
          [=](const toml::node& node, Scene& s) {
            const Choices<std::string> choices = method_choices();
            std::vector<std::string> values;
            for (const auto& element : read_array(path, node)) values.push_back(read_choice(path, element, choices));
            if (values.empty()) refuse(path, node, "must name at least one method");
            access(s) = values;
          },
          [=](const Scene& s) {
            std::string text = "[";
            for (const auto& m : access(const_cast<Scene&>(s))) text += (text.size() > 1 ? ", \"" : "\"") + m + "\"";
            return text + "]";
          }};
}

}  // namespace qflow::compare::schema
