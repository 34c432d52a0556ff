#pragma once

#include <filesystem>
#include <iosfwd>

namespace mitori::tools {

// `mitori bag info FILE [--json]`: header, indexed or not, duration, size, message and chunk
// counts, compression per codec with its ratio, one row per channel (with the loss counts the
// recorder left in the "mitori.loss" metadata) and every metadata record. Returns 0; 1 with a
// message on `err` for a corrupt file or one without summary (suggesting `mitori bag recover`).
int bag_info(const std::filesystem::path& file, bool json, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
