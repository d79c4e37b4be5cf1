#include "compare/report/gnuplot.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include "compare/atomic_file.h"

namespace qflow::compare::report {
namespace {

namespace fs = std::filesystem;

// The whole content of a text file ("" when it cannot be read).
std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The gnuplot script of a chart: the plot drawn once as PNG and once as SVG. The variable
// `suffix` (empty unless set on the command line) lets the report draw to temporary names.
std::string gnuplot_script(const Chart& chart) {
  std::string script = "# qflow report chart " + chart.name +
                       ". Re-plot inside this directory with: gnuplot " + chart.name + ".gp\n" +
                       "if (!exists(\"suffix\")) suffix = ''\nset encoding utf8\n";
  const std::pair<const char*, const char*> terminals[] = {
      {"png", "pngcairo size 1000,640 noenhanced font 'Sans,11' background rgb 'white'"},
      {"svg", "svg size 1000,640 noenhanced font 'Sans,11' background rgb 'white'"}};
  for (const auto& [extension, terminal] : terminals) {
    script += std::string("\nset terminal ") + terminal + "\n" + "set output " +
              gnuplot_string(chart.name + "." + extension) + ".suffix\n" + chart.plot +
              "unset output\n";
  }
  return script;
}

// The exit status and diagnostics of one gnuplot run.
struct GnuplotRun {
  int exit_status;
  std::string messages;
};

// Runs gnuplot on one script inside the charts directory, drawing to temporary names
// (suffix '.tmp'); its standard output and error are collected.
GnuplotRun run_gnuplot(const fs::path& gnuplot, const fs::path& charts, const std::string& script) {
  const fs::path log = charts / (script + ".log.tmp");
  std::string program = gnuplot.string(), option = "-e", suffix = "suffix='.tmp'", file = script;
  const std::string directory = charts.string(), log_name = log.string();
  char* argv[] = {program.data(), option.data(), suffix.data(), file.data(), nullptr};
  const pid_t pid = ::fork();
  if (pid < 0) return {-1, "cannot start gnuplot (fork failed)"};
  if (pid == 0) {
    const int input = ::open("/dev/null", O_RDONLY);
    const int output = ::open(log_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (input < 0 || output < 0 || ::chdir(directory.c_str()) != 0) ::_exit(126);
    ::dup2(input, STDIN_FILENO);
    ::dup2(output, STDOUT_FILENO);
    ::dup2(output, STDERR_FILENO);
    ::execv(argv[0], argv);
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  GnuplotRun result{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status),
                    read_text(log)};
  std::error_code ignored;
  fs::remove(log, ignored);
  return result;
}

}  // namespace

std::optional<fs::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream directories(path);
  std::string directory;
  while (std::getline(directories, directory, ':')) {
    if (directory.empty()) continue;
    const fs::path candidate = fs::path(directory) / program;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
  }
  return std::nullopt;
}

std::optional<std::string> draw(const Chart& chart, const fs::path& charts,
                                const std::optional<fs::path>& gnuplot) {
  write_file_atomically(charts / (chart.name + ".dat"), chart.data);
  write_file_atomically(charts / (chart.name + ".gp"), gnuplot_script(chart));
  if (!gnuplot) return "gnuplot was not found on PATH";
  const auto run = run_gnuplot(*gnuplot, charts, chart.name + ".gp");
  const fs::path png = charts / (chart.name + ".png"), svg = charts / (chart.name + ".svg");
  const fs::path png_temporary = png.string() + ".tmp", svg_temporary = svg.string() + ".tmp";
  std::optional<std::string> problem;
  if (run.exit_status != 0)
    problem =
        "gnuplot failed (exit status " + std::to_string(run.exit_status) + "):\n" + run.messages;
  else if (!fs::exists(png_temporary) || !fs::exists(svg_temporary))
    problem = "gnuplot wrote no PNG or no SVG:\n" + run.messages;
  if (problem) {
    std::error_code ignored;
    fs::remove(png_temporary, ignored);
    fs::remove(svg_temporary, ignored);
    return problem;
  }
  fs::rename(png_temporary, png);
  fs::rename(svg_temporary, svg);
  return std::nullopt;
}

}  // namespace qflow::compare::report
