// One service's output: split into lines, appended raw to its own log file and printed on the
// launcher's console behind the service's (coloured) name, so several services can share one
// terminal and still be told apart.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

namespace mitori::tools {

class ServiceLog {
 public:
  // `prefix` is what goes before each console line (padded, maybe coloured).
  ServiceLog(std::filesystem::path file, std::string prefix, std::FILE* console);
  ServiceLog(const ServiceLog&) = delete;
  ServiceLog& operator=(const ServiceLog&) = delete;
  ~ServiceLog();

  void feed(const char* data, size_t size);
  // A partial last line (no newline before the process ended) is printed too.
  void finish_partial_line();
  // A line of the launcher's own about this service (start, exit), in the file and on console.
  void note(const std::string& text);

  const std::filesystem::path& file() const { return path_; }

 private:
  void emit(const std::string& line);

  std::filesystem::path path_;
  std::string prefix_;
  std::FILE* console_;
  std::FILE* file_ = nullptr;
  std::string partial_;
};

// ANSI colour for the i-th service, or "" when colour is off.
std::string colour_for(size_t index, bool enabled);
std::string colour_reset(bool enabled);

}  // namespace mitori::tools
