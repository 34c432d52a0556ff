// Every Cyclone C call goes through one check: a failure becomes a DdsError carrying the call
// that failed and Cyclone's own text for the return code.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace mitori::mesh {

class DdsError : public std::runtime_error {
 public:
  DdsError(std::string_view call, dds_return_t rc);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// A setup error of the mesh layer (a topic not in the catalogue, a type mismatch).
class SetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Returns rc when it is not an error (entities and counts are >= 0), throws otherwise.
inline dds_return_t check(dds_return_t rc, std::string_view call) {
  if (rc < 0) throw DdsError(call, rc);
  return rc;
}

// The outcome of a steady-state operation that callers handle (a write that timed out, a
// reader that is gone): a value, never an exception.
class [[nodiscard]] Status {
 public:
  Status() = default;
  explicit Status(dds_return_t rc) : rc_(rc < 0 ? rc : DDS_RETCODE_OK) {}
  bool ok() const { return rc_ == DDS_RETCODE_OK; }
  explicit operator bool() const { return ok(); }
  dds_return_t code() const { return rc_; }
  std::string message() const { return dds_strretcode(rc_); }

 private:
  dds_return_t rc_ = DDS_RETCODE_OK;
};

}  // namespace mitori::mesh

// Checks a Cyclone call and names it in the error: MITORI_DDS(dds_create_writer(pp, tp, q, nullptr)).
#define MITORI_DDS(call) ::mitori::mesh::check((call), #call)
