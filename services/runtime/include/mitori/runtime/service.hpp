// What a service implements. The Runner owns the lifecycle and calls these in order:
// configure -> activate -> tick ... tick -> deactivate. Readers, writers and handlers are
// created in configure; data handlers run on the Dispatcher's thread, tick on the runner's.
#pragma once

#include <spdlog/logger.h>

#include <chrono>
#include <string>

#include "mitori/mesh/dispatcher.hpp"
#include "mitori/mesh/participant.hpp"

namespace mitori::runtime {

struct ServiceHealth {
  bool degraded = false;
  std::string detail;  // rates, counters, the last problem; shown by tools
};

// What a service may use while it runs.
struct Context {
  const mesh::Participant& participant;
  mesh::Dispatcher& dispatcher;
  spdlog::logger& log;
  std::string service_name;
  std::string host;
};

class Service {
 public:
  virtual ~Service() = default;

  // Create readers, writers and handlers. Throw on a setup error; the runner reports it.
  virtual void configure(Context& ctx) = 0;
  // Start producing (the dispatcher is already running).
  virtual void activate() {}
  // Called by the runner at tick_period(); the place for periodic production.
  virtual void tick(std::chrono::steady_clock::time_point now) { static_cast<void>(now); }
  virtual std::chrono::nanoseconds tick_period() const { return std::chrono::milliseconds(100); }
  // Stop producing; the dispatcher is stopped after this returns.
  virtual void deactivate() {}

  virtual ServiceHealth health() const { return {}; }
};

}  // namespace mitori::runtime
