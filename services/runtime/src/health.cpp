#include "health.hpp"

#include <unistd.h>

namespace mitori::runtime {

HealthReporter::HealthReporter(const mesh::Participant& participant, const std::string& service,
                               const std::string& host)
    : writer_(participant, "health"), started_(std::chrono::steady_clock::now()) {
  idl::copy_bounded(sample_.service, service);
  idl::copy_bounded(sample_.host, host);
  idl::copy_bounded(sample_.header.frame_id, "");
  sample_.pid = static_cast<int32_t>(getpid());
}

mesh::Status HealthReporter::publish(mitori_system_ServiceState state, const std::string& detail) {
  sample_.header.stamp_ns = dds_time();
  ++sample_.header.seq;
  sample_.state = state;
  sample_.uptime_ms = static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - started_).count());
  idl::copy_bounded(sample_.detail, detail);
  return writer_.write(sample_);
}

}  // namespace mitori::runtime
