#pragma once

#include <spdlog/logger.h>

#include <memory>
#include <span>
#include <string>

#include "mitori/session/note.hpp"

namespace mitori::runtime {

// A logger named after the service that writes to stderr and, when `file` is not empty, to
// that file too. `level` is an spdlog level name (trace, debug, info, warn, error, critical,
// off); throws std::invalid_argument on an unknown one.
std::shared_ptr<spdlog::logger> make_logger(const std::string& service, const std::string& level,
                                            const std::string& file);

// Each of a session core's notes at its level.
void log_notes(spdlog::logger& log, std::span<const session::Note> notes);

}  // namespace mitori::runtime
