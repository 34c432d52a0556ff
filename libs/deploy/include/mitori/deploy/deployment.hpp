// A deployment file (deploy/*.yaml, schema in deploy/README.md) as plain values: which
// services run on which lab machine, with which config, and how the machines reach each
// other. Pure: no DDS, so `mitori deploy check` runs on any machine.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mitori::deploy {

// One problem in a deployment file: where (file:line and the path inside the document, such as
// "hosts[1].services[0].program") and what is wrong, with the offending value.
struct Problem {
  std::string file;
  int line = 0;      // 1-based; 0 when the problem has no single place (a key missing from
                     // the top level, an unreadable file); a key missing from a nested map
                     // is placed at that map
  std::string path;  // "hosts[1].services[0].program"
  std::string message;

  std::string to_string() const;  // "lab.yaml:23: hosts[1].services[0].program: ..."
};

// Thrown by load() with every problem found, not just the first.
class DeploymentError : public std::runtime_error {
 public:
  explicit DeploymentError(std::vector<Problem> problems);
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  std::vector<Problem> problems_;
};

enum class RestartPolicy { never, on_failure, always };
const char* to_string(RestartPolicy policy);

struct Restart {
  RestartPolicy policy = RestartPolicy::on_failure;
  double initial_delay_s = 0.5;  // first restart after this long, doubling per crash ...
  double max_delay_s = 10.0;     // ... up to this
  double reset_after_s = 30.0;   // a run this long counts as healthy: the delay starts over
  int max_restarts = 0;          // crashes in a row before giving up; 0: never give up
};

struct ServiceSpec {
  std::string name;                     // --name on the health topic; unique in the deployment
  std::string program;                  // a known service, e.g. "frame_source" -> mitori-frame-source
  std::filesystem::path config;         // absolute; empty: the service's defaults
  std::filesystem::path qos_overrides;  // absolute; empty: the deployment's (if any)
  std::string log_level = "info";
  std::vector<std::string> args;  // extra command-line arguments, appended
  std::map<std::string, std::string> env;
  Restart restart;
  std::vector<int> cpu_affinity;  // empty: no pinning
  int realtime_priority = 0;      // SCHED_FIFO 1..99; 0: the normal scheduler
  double stop_timeout_s = 5.0;    // SIGTERM, then SIGKILL after this long
};

struct HostSpec {
  std::string name;
  std::string interface;  // a network interface name ("enp3s0") or empty
  std::string address;    // the host's IP address on that network, or empty
  bool multicast = true;  // false: discovery by unicast peers (the other hosts' addresses)
  std::vector<ServiceSpec> services;
};

// Cyclone settings shared by every host; the defaults fit depth frames on a wired LAN.
struct DdsSettings {
  double lease_duration_s = 5.0;               // how long a silent peer is kept (rides out link cuts)
  std::string socket_receive_buffer = "10MB";  // asked for; the kernel's rmem_max caps it
  std::string socket_send_buffer = "2MB";
  std::string max_message_size = "65500B";  // UDP payload
  std::string fragment_size = "62000B";     // DDSI fragment of a large sample
  int max_participants = 60;                // MaxAutoParticipantIndex for unicast discovery
};

struct Deployment {
  std::filesystem::path file;  // absolute path of the file it was loaded from
  std::string name;
  int domain = 0;
  std::filesystem::path qos_overrides;  // absolute, or empty
  std::filesystem::path log_dir;        // absolute, or empty: the launcher's default
  DdsSettings dds;
  std::vector<HostSpec> hosts;
  // Topics written by programs outside this file (another deployment, a lab's own node): the
  // topic-graph check takes them as written.
  std::vector<std::string> external_topics;
  // The part pair every service that reads models gets (`mitori launch` passes --parts): a
  // pair of the models/ catalogue by name, or an absolute folder (the file gives it relative to
  // its own folder). Empty: each service's config says.
  std::string parts;
  // How the hosts' clocks agree ("ptp", "chrony"): required when a control loop spans hosts
  // (their setpoints are judged by the age of their stamps). Empty: not named.
  std::string clock_sync;

  const HostSpec* find_host(const std::string& name) const;
  std::vector<std::string> host_names() const;
};

// A Cyclone memory size ("65500B", "10MB", "2 MiB"; kB and MB count in 1024s, as Cyclone
// reads them) in bytes; nothing when Cyclone would not read it.
std::optional<int64_t> memsize_bytes(const std::string& text);

// A config value of a service, as the service reads it: `key` at the top level of its config,
// or `fallback` when the service has no config or the config does not set it.
struct ConfigValue {
  std::string key;
  std::string fallback;
};

// A topic a program reads or writes, and what it depends on.
struct TopicUse {
  std::string topic;
  // Read only when the config's value of only_when.key is `value` (a depth camera reads the world
  // only when it renders); an empty key: always.
  struct Condition {
    std::string key, value, fallback;
  } only_when;
  // The instance of a keyed topic it reads or writes, named by its config (the world_id of
  // world_truth); an empty key: every instance. A reader whose value is empty reads any.
  ConfigValue instance;
};

// The files a program reads that every service of a deployment must share.
struct SharedFiles {
  bool parts = false;        // the part pair's models (--parts)
  bool calibration = false;  // the camera calibration (config key `calibration`)
  bool cell = false;         // the cell geometry (config key `cell`)
};

struct Program {
  std::string executable;  // in the install's bin/ ("mitori-frame-source")
  std::vector<TopicUse> reads;
  std::vector<TopicUse> writes;
  SharedFiles files;
};

// The programs mitori ships, by the name a deployment's `program:` gives (the one table of what
// each runs, reads, writes and shares).
const std::map<std::string, Program>& programs();
const Program* find_program(const std::string& program);  // nullptr if unknown

// The topics of the control path (arm and hand setpoints and states, the simulated fingertip
// contact): stamped every cycle and judged by their age at the other end. Services linked by
// them form a control loop, which must share a host's clock or name the clock synchronisation.
const std::vector<std::string>& control_topics();

// Where the topic graph of a deployment is broken, one sentence each:
//  - a topic a service reads that no service of the file writes (nor external_topics lists):
//    "service perception (host vision-pc, perception) reads depth_frames, which no service ...";
//    for a keyed topic, the instance it reads must be written (a camera rendering world 'sim'
//    is not served by the robot cell's world 'cell');
//  - a control loop whose services run on more than one host while the file names no
//    clock_sync.
// What a service reads can depend on its config (a depth camera rendering, not playing a folder;
// a hand on its simulated driver). Empty when the graph is whole.
std::vector<std::string> topic_graph_problems(const Deployment& d);

// Where the services of a deployment do not share one camera calibration or one cell geometry
// (each config's `calibration:` / `cell:`, relative to the config's folder; the shipped file when
// it names none), or such a file does not load (named with its file, line, field and value).
std::vector<std::string> shared_file_problems(const Deployment& d);

// Reads and validates a file; relative paths in it are relative to the file's folder. Throws
// DeploymentError listing every problem (unknown key, unknown program, duplicate host or
// service name, missing config or QoS file, bad interface name or address, out-of-range
// values, a unicast host without an address to reach it by).
Deployment load(const std::filesystem::path& file);
Deployment parse(const std::string& yaml_text, const std::filesystem::path& file);

// The Cyclone DDS XML for one host: its interface, multicast on or off, unicast peers (the
// addresses of the hosts that need them), socket buffers and message sizes. Throws
// std::invalid_argument for an unknown host.
std::string cyclone_xml(const Deployment& deployment, const std::string& host);

// The environment variables mitori sets for every service from the file (its DDS config, its
// host, its domain); a service's env: may not set them.
inline constexpr const char* kReservedEnvironment[] = {"CYCLONEDDS_URI", "MITORI_HOST", "MITORI_DOMAIN"};

// How one service of a host is started, the same under `mitori launch` and under systemd: the
// program, its arguments and what mitori puts in its environment.
struct ServiceCommand {
  std::string executable;         // the program's file name ("mitori-frame-source"); found in a bin folder
  std::vector<std::string> args;  // after argv[0]
  // CYCLONEDDS_URI and MITORI_HOST, then the service's env: (by name).
  std::vector<std::pair<std::string, std::string>> env;
};
// `dds_config` is the host's Cyclone XML (cyclone_xml()) where the service will find it.
ServiceCommand service_command(const Deployment& deployment, const HostSpec& host, const ServiceSpec& service,
                               const std::filesystem::path& dds_config);

struct SystemdOptions {
  std::filesystem::path prefix;  // the installed tree on the target machine: <prefix>/bin holds mitori
                                 // and the service programs
  std::string user = "mitori";   // User= of every service
  std::string group;             // Group=; empty: the user's name
};
struct UnitFile {
  std::string name;  // "mitori-lab-camera.service"
  std::string text;
};
// One host's systemd units: a Type=notify service per service of the host
// (mitori-<deployment>-<service>.service) and the target that starts and stops them together
// (mitori-<deployment>.target), the target last. None for a host that runs no services. Throws
// std::invalid_argument for an unknown host.
std::vector<UnitFile> systemd_units(const Deployment& deployment, const std::string& host,
                                    const SystemdOptions& options);

}  // namespace mitori::deploy
