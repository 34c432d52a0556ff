#pragma once

#include <iosfwd>
#include <string>

namespace mitori::tools {

// `mitori analyze FILE.json`: reads a contact relation, prints its motion-DOF analysis as
// JSON. Returns the exit code: 0, or 1 with a message on `err` naming the bad field.
int analyze(const std::string& path, std::ostream& out, std::ostream& err);

}  // namespace mitori::tools
