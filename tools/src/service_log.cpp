#include "service_log.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace mitori::tools {

namespace {
// A line longer than this is cut, so a service printing without newlines cannot grow memory.
constexpr size_t kMaxLine = 16 * 1024;
}  // namespace

ServiceLog::ServiceLog(std::filesystem::path file, std::string prefix, std::FILE* console)
    : path_(std::move(file)), prefix_(std::move(prefix)), console_(console) {
  file_ = std::fopen(path_.c_str(), "ae");  // append: a restart keeps the crash's output
  if (file_ == nullptr) throw std::runtime_error(path_.string() + ": cannot open for writing: " + strerror(errno));
}

ServiceLog::~ServiceLog() {
  finish_partial_line();
  if (file_ != nullptr) std::fclose(file_);
}

void ServiceLog::feed(const char* data, size_t size) {
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      emit(partial_);
      partial_.clear();
    } else if (partial_.size() < kMaxLine) {
      partial_.push_back(data[i]);
    }
  }
  std::fflush(file_);
  std::fflush(console_);
}

void ServiceLog::finish_partial_line() {
  if (partial_.empty()) return;
  emit(partial_);
  partial_.clear();
  std::fflush(file_);
  std::fflush(console_);
}

void ServiceLog::note(const std::string& text) {
  finish_partial_line();
  emit("[launch] " + text);
  std::fflush(file_);
  std::fflush(console_);
}

void ServiceLog::emit(const std::string& line) {
  std::fprintf(file_, "%s\n", line.c_str());
  std::fprintf(console_, "%s%s\n", prefix_.c_str(), line.c_str());
}

std::string colour_for(size_t index, bool enabled) {
  if (!enabled) return "";
  static const char* const colours[] = {"\033[36m", "\033[33m", "\033[35m", "\033[32m", "\033[34m", "\033[31m"};
  return colours[index % (sizeof colours / sizeof colours[0])];
}

std::string colour_reset(bool enabled) { return enabled ? "\033[0m" : ""; }

}  // namespace mitori::tools
