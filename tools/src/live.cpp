#include "live.hpp"
#include "units.hpp"

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <termios.h>
#include <unistd.h>

namespace mitori::tools {
namespace {

volatile std::sig_atomic_t g_stop = 0;
// A terminal mode to put back if a second Ctrl-C ends the process (play's raw keyboard).
termios g_saved_terminal{};
volatile std::sig_atomic_t g_terminal_saved = 0;

void on_signal(int) {
  if (g_stop != 0) {
    // A second Ctrl-C: the user means it. tcsetattr is async-signal-safe.
    if (g_terminal_saved != 0) tcsetattr(STDIN_FILENO, TCSANOW, &g_saved_terminal);
    _exit(130);
  }
  g_stop = 1;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ToolError("--dds-config " + path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void add_live_options(CLI::App& app, LiveOptions& options) {
  options.domain = mesh::default_domain();
  app.add_option("--domain", options.domain, "DDS domain id (default: $MITORI_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-config", options.dds_config, "Cyclone DDS XML config file (default: $CYCLONEDDS_URI)")
      ->check(CLI::ExistingFile);
  // Each command says what it waits for (main.cpp).
  app.add_option("--wait", options.wait_s, "how long to wait for the topic's writers to appear, s")
      ->capture_default_str();
}

void restore_terminal_on_exit(const ::termios& saved) {
  g_saved_terminal = saved;
  g_terminal_saved = 1;
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);  // a closed ssh session stops a recording cleanly too
}
bool stop_requested() { return g_stop != 0; }
void request_stop() { g_stop = 1; }

Session::Session(const LiveOptions& options) : options_(options), qos_config_(qos::QosConfig::load_default()) {
  mesh::ParticipantOptions po;
  if (!options.dds_config.empty()) po.cyclone_config = read_file(options.dds_config);
  participant_ = std::make_unique<mesh::Participant>(options.domain, qos_config_, po);
  discovery_ = std::make_unique<mesh::Discovery>(*participant_);
}

std::vector<mesh::EndpointInfo> Session::find_writers(const std::string& topic) {
  const auto timeout = seconds(options_.wait_s);
  discovery_->wait_for([&](const mesh::Discovery& d) { return !d.writers(topic).empty() || stop_requested(); },
                       timeout);
  auto writers = discovery_->writers(topic);
  if (writers.empty()) {
    std::string seen;
    for (const auto& t : discovery_->topics()) seen += (seen.empty() ? "" : ", ") + t;
    throw ToolError(
        "no writer on topic '" + topic + "' on domain " + std::to_string(options_.domain) + " after " +
        std::to_string(options_.wait_s) + " s" +
        (seen.empty() ? " (no topics seen at all: wrong --domain or network?)" : "; topics with endpoints: " + seen));
  }
  return writers;
}

std::shared_ptr<const mesh::DynamicType> Session::resolve_type(const std::vector<mesh::EndpointInfo>& writers) {
  const mesh::EndpointInfo* with_info = nullptr;
  for (const auto& w : writers) {
    if (w.type_info != nullptr) {
      with_info = &w;
      break;
    }
  }
  if (with_info == nullptr)
    throw ToolError("the writers of '" + writers.front().topic + "' (type " + writers.front().type_name +
                    ") advertise no XTypes type information, so the type cannot be discovered");
  try {
    const auto timeout = seconds(std::max(options_.wait_s, 1.0));
    return mesh::DynamicType::resolve(*participant_, with_info->type_info.get(), timeout);
  } catch (const mesh::SetupError& e) {
    throw ToolError("type " + with_info->type_name + " of '" + with_info->topic +
                    "' cannot be discovered: " + e.what());
  }
}

std::string Session::who(const mesh::EndpointInfo& e) const {
  const auto* p = discovery_->participant(e.participant_key);
  if (p == nullptr) return "participant " + e.participant_key.substr(0, 17);
  return p->host + "/" + p->process + "(" + p->pid + ")";
}

DataWait::DataWait(const mesh::Participant& participant)
    : waitset_(MITORI_DDS(dds_create_waitset(participant.handle()))) {}

void DataWait::add(const mesh::RawReader& reader) {
  const dds_entity_t cond = MITORI_DDS(dds_create_readcondition(reader.handle(), DDS_ANY_STATE));
  MITORI_DDS(dds_waitset_attach(waitset_.get(), cond, 0));
}

void DataWait::wait(std::chrono::nanoseconds timeout) { dds_waitset_wait(waitset_.get(), nullptr, 0, timeout.count()); }

void print_downgrades(const mesh::MatchingQos& m, std::ostream& err) {
  for (const auto& d : m.downgrades) err << "note: " << d << "\n";
}

int run_tool(std::ostream& err, const std::function<int()>& fn) {
  try {
    return fn();
  } catch (const ToolError& e) {
    err << "mitori: " << e.what() << "\n";
    return 1;
  } catch (const mesh::DdsError& e) {
    err << "mitori: DDS error: " << e.what() << "\n";
    return 1;
  } catch (const mesh::SetupError& e) {
    err << "mitori: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    // Bad files, I/O: the user's input, not the configuration.
    err << "mitori: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mitori::tools
