// Where a service finds the files mitori ships: an installed tree is <prefix>/bin/<exe> next to
// <prefix>/share/mitori/..., wherever the prefix was copied; the build tree uses the sources.
#pragma once

#include <filesystem>
#include <string>

namespace mitori::runtime {

// The CAD models (peg.off, holed_block.off).
std::filesystem::path models_dir();
// <dir>/<name>.off, with models_dir() when `dir` is empty (a service's models_dir key unset).
std::filesystem::path model_file(const std::string& dir, const std::string& name);

}  // namespace mitori::runtime
