#include <fstream>
#include <sstream>

#include "yaml_errors.hpp"

namespace mitori::qos::detail {

std::string read_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open " + what + " file");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace mitori::qos::detail
