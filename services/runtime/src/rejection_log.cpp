#include "mitori/runtime/rejection_log.hpp"

#include <spdlog/spdlog.h>

#include <cctype>

namespace mitori::runtime {

std::string RejectionLog::kind_of(const std::string& why) {
  std::string kind;
  for (const char c : why) {
    const bool numeric = std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-';
    if (!numeric)
      kind += c;
    else if (kind.empty() || kind.back() != '#')
      kind += '#';
  }
  return kind;
}

bool RejectionLog::note(const std::string& why, Clock::time_point now) {
  ++count_;
  last_ = why;
  const auto [it, first] = kinds_.try_emplace(kind_of(why));
  Kind& k = it->second;
  if (!first && now - k.last_logged < period_) {
    ++k.unlogged;
    return false;
  }
  unlogged_ = k.unlogged;
  k.unlogged = 0;
  k.last_logged = now;
  return true;
}

void RejectionLog::report(spdlog::logger& log, const char* what, const std::string& why, Clock::time_point now) {
  if (!note(why, now)) return;
  log.warn("rejected {}: {} ({} rejected, {} more like it since the last report)", what, why, count_, unlogged_);
}

}  // namespace mitori::runtime
