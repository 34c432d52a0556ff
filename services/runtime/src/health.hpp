// Publishes this process's entry on the health topic.
#pragma once

#include <chrono>
#include <string>

#include "mitori/mesh/writer.hpp"

namespace mitori::runtime {

class HealthReporter {
 public:
  HealthReporter(const mesh::Participant& participant, const std::string& service, const std::string& host);

  // Steady-state: a failed write is returned, not thrown (the caller logs it).
  mesh::Status publish(mitori_system_ServiceState state, const std::string& detail);

 private:
  mesh::Writer<mitori_system_Health> writer_;
  mitori_system_Health sample_{};
  std::chrono::steady_clock::time_point started_;
};

}  // namespace mitori::runtime
