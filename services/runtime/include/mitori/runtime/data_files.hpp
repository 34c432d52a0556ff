// Where a service finds the files mitori ships: an installed tree is <prefix>/bin/<exe> next to
// <prefix>/share/mitori/..., wherever the prefix was copied; the build tree uses the sources.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mitori/runtime/config.hpp"

namespace mitori::runtime {

// The part pair every service and report uses unless told otherwise: the thesis's square peg.
inline constexpr const char* kDefaultParts = "square_peg";

// The catalogue of part pairs: one folder per pair under it (models/<pair>/).
std::filesystem::path models_dir();

// A part pair's folder, which holds peg.off (the grasped part) and block.off (the part it goes
// into). `parts` is a pair of the catalogue by name, or a folder of the user's own when it holds
// a '/' (relative to the working directory). Throws std::invalid_argument naming what was
// looked for and where, and the catalogue's pairs, when the folder or a model is missing.
std::filesystem::path parts_dir(const std::string& parts);

// A service config's `parts` key (default kDefaultParts) as parts_dir; throws ConfigError
// naming the file.
std::filesystem::path read_parts(ConfigMap& config);

// The pairs of the catalogue, by name, sorted.
std::vector<std::string> catalogue_parts();

}  // namespace mitori::runtime
