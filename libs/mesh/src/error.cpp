#include "mitori/mesh/error.hpp"

namespace mitori::mesh {

DdsError::DdsError(std::string_view call, dds_return_t rc)
    : std::runtime_error(std::string(call) + " failed: " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")"),
      code_(rc) {}

}  // namespace mitori::mesh
