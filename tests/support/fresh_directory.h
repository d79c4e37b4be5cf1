#pragma once
// A scratch folder of the test's own under the system's temporary folder, named after the test
// and the process (so that tests run at once never share one), emptied if it exists.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace qflow::testing {

inline std::filesystem::path fresh_directory(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("qflow-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace qflow::testing
