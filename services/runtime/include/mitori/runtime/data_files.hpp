// Where a service finds the files mitori ships: an installed tree is <prefix>/bin/<exe> next to
// <prefix>/share/mitori/..., wherever the prefix was copied; the build tree uses the sources.
#pragma once

#include <filesystem>

namespace mitori::runtime {

// The CAD models (peg.off, holed_block.off).
std::filesystem::path models_dir();

}  // namespace mitori::runtime
