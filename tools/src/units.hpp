// How the tools turn user-facing numbers into durations and byte counts into text.
#pragma once

#include <chrono>
#include <cstdio>
#include <iterator>
#include <string>

namespace mitori::tools {

// Seconds as given on the command line (fractions allowed).
inline std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

// "512 B", "1.5 KiB", "600.0 KiB", "2.7 GiB".
inline std::string human_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  std::size_t u = 0;
  while (bytes >= 1024.0 && u + 1 < std::size(units)) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

}  // namespace mitori::tools
