#include "compare/resources.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

#include "compare/scene.h"

namespace qflow::compare {

double physical_memory_bytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

void require_memory(double bytes, const std::string& what) {
  const double available = 0.8 * physical_memory_bytes();  // leave room for the system
  if (bytes > available) {
    char text[256];
    std::snprintf(text, sizeof text, " needs about %.1f GiB, more than the %.1f GiB this machine can give",
                  bytes / (1u << 30), available / (1u << 30));
    throw SceneError(what + text);
  }
}

void reset_peak_rss() {
  // Linux (>= 4.0): writing 5 to clear_refs resets the peak resident set size (VmHWM).
  std::FILE* file = std::fopen("/proc/self/clear_refs", "w");
  if (file == nullptr) return;
  std::fputs("5", file);
  std::fclose(file);
}

double peak_rss_mb() {
  // VmHWM of /proc/self/status, in kB; getrusage's ru_maxrss as the fallback (it is not reset).
  if (std::FILE* file = std::fopen("/proc/self/status", "r")) {
    char line[256];
    double kilobytes = -1.0;
    while (std::fgets(line, sizeof line, file) != nullptr) {
      if (std::sscanf(line, "VmHWM: %lf kB", &kilobytes) == 1) break;
    }
    std::fclose(file);
    if (kilobytes >= 0.0) return kilobytes / 1024.0;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace qflow::compare
