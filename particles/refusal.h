#pragma once
// How particles/ refuses parameters it cannot run: std::invalid_argument with a message that
// names the parameter, its value and what is allowed (compare/ turns it into a SceneError).
#include <sstream>
#include <stdexcept>
#include <string>

namespace qflow::particles::detail {

[[noreturn]] inline void refuse(const std::string& what) { throw std::invalid_argument(what); }

// A parameter's value as the message prints it (shortest form, as std::ostream gives it).
inline std::string number(double x) {
  std::ostringstream text;
  text << x;
  return text.str();
}

}  // namespace qflow::particles::detail
