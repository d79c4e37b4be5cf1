#pragma once
// The qflow command as the tests run it, the way scripts do: a child process in a working
// folder of the test's own, with extra environment variables. QFLOW_EXECUTABLE is the built
// qflow (tests/CMakeLists.txt defines it for the executables that run it).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace qflow::testing {

struct Outcome {
  int status;          // the exit status; a qflow killed by signal S shows as 128 + S (the shell's)
  std::string output;  // stdout and stderr
};

// Runs a shell command line; its output and exit status.
inline Outcome run_shell(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (pipe != nullptr && std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pipe != nullptr ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// Runs `qflow arguments` in cwd with `environment` (VAR=value ...) prepended.
inline Outcome run_qflow(const std::string& arguments, const std::filesystem::path& cwd,
                         const std::string& environment = "") {
  return run_shell("cd '" + cwd.string() + "' && " + environment + " '" QFLOW_EXECUTABLE "' " + arguments + " 2>&1");
}

#ifdef QFLOW_MPIEXEC
// Runs `mpirun -n ranks qflow arguments`: oversubscribed (more ranks than this machine's
// cores) and allowed as root, as CI runs it.
inline Outcome run_qflow_on_ranks(int ranks, const std::string& arguments, const std::filesystem::path& cwd,
                                  const std::string& environment = "") {
  return run_shell("cd '" + cwd.string() + "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
                   environment + " '" QFLOW_MPIEXEC "' -n " + std::to_string(ranks) + " --oversubscribe '" QFLOW_EXECUTABLE
                   "' " + arguments + " 2>&1");
}
#endif

// A test with a fresh, empty working folder of its own (cwd_), removed afterwards.
class WorkingFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    cwd_ = std::filesystem::temp_directory_path() /
           ("qflow-" + std::string(test->test_suite_name()) + "-" + std::to_string(::getpid()) + "-" + test->name());
    std::filesystem::remove_all(cwd_);
    std::filesystem::create_directories(cwd_);
  }
  void TearDown() override { std::filesystem::remove_all(cwd_); }
  std::filesystem::path cwd_;
};

}  // namespace qflow::testing
