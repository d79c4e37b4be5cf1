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

double peak_rss_mb() {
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
