#pragma once

#include <filesystem>
#include <iosfwd>

namespace mitori::tools {

// The default output of `mitori bag recover IN`: IN with ".recovered.mcap" for its extension.
std::filesystem::path default_recover_output(const std::filesystem::path& in);

// `mitori bag recover IN [-o OUT]`: copies the complete chunks of IN into an indexed OUT and
// prints what was kept and dropped. Returns 0 if IN was complete or something was recovered,
// 1 otherwise (and then no OUT is left behind).
int bag_recover(const std::filesystem::path& in, const std::filesystem::path& out, std::ostream& out_stream,
                std::ostream& err);

}  // namespace mitori::tools
