// What every live verb (topics, info, echo, hz, bw, pub, record, play) shares: one participant
// on the chosen domain, discovery, finding a topic's writers and their type, Ctrl-C.
#pragma once

#include <CLI/CLI.hpp>
#include <termios.h>

#include <chrono>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mitori/mesh/discovery.hpp"
#include "mitori/mesh/dynamic.hpp"
#include "mitori/mesh/participant.hpp"
#include "mitori/qos/catalogue.hpp"

namespace mitori::tools {

// A failure the user can act on (no such topic, type not discoverable): printed as is, exit 1.
class ToolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LiveOptions {
  int domain = 0;
  std::string dds_config;  // a Cyclone XML file; CYCLONEDDS_URI applies when empty
  double wait_s = 5.0;     // how long to wait for a topic's writers to appear
};
// --domain (default $MITORI_DOMAIN or 0), --dds-config, --wait.
void add_live_options(CLI::App& app, LiveOptions& options);

// SIGINT/SIGTERM set a flag the loops poll; a second one ends the process at once.
void install_stop_handlers();
bool stop_requested();
void request_stop();
// Raw terminal modes are restored even when a second signal ends the process at once.
void restore_terminal_on_exit(const ::termios& saved);

class Session {
 public:
  explicit Session(const LiveOptions& options);
  mesh::Participant& participant() { return *participant_; }
  mesh::Discovery& discovery() { return *discovery_; }
  const qos::QosConfig& qos_config() const { return qos_config_; }
  const LiveOptions& options() const { return options_; }

  // The writers of `topic`, waiting up to --wait for one to appear. Throws ToolError naming the
  // topics that do exist when there is none.
  std::vector<mesh::EndpointInfo> find_writers(const std::string& topic);
  // The type the writers advertise, resolved through type lookup. Throws ToolError saying why.
  std::shared_ptr<const mesh::DynamicType> resolve_type(const std::vector<mesh::EndpointInfo>& writers);
  // "host/process(pid)" of an endpoint's participant.
  std::string who(const mesh::EndpointInfo& e) const;

 private:
  LiveOptions options_;
  qos::QosConfig qos_config_;
  std::unique_ptr<mesh::Participant> participant_;
  std::unique_ptr<mesh::Discovery> discovery_;
};

// Waits for data on any of several raw readers (one waitset), so loops stay responsive to
// Ctrl-C and to their own deadlines.
class DataWait {
 public:
  explicit DataWait(const mesh::Participant& participant);
  void add(const mesh::RawReader& reader);
  void wait(std::chrono::nanoseconds timeout);

 private:
  mesh::Entity waitset_;
};

// Prints what reader_qos_matching had to give up, one "note:" line each.
void print_downgrades(const mesh::MatchingQos& m, std::ostream& err);

// Runs `fn`, turning the errors users can cause into a message and an exit code.
int run_tool(std::ostream& err, const std::function<int()>& fn);

}  // namespace mitori::tools
