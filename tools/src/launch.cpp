#include "launch.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "deploy_common.hpp"
#include "host_network.hpp"
#include "live.hpp"
#include "supervisor.hpp"

extern char** environ;

namespace mitori::tools {

namespace fs = std::filesystem;

namespace {

fs::path find_program(const std::string& executable, const std::string& bin_dir) {
  std::vector<fs::path> dirs;
  if (!bin_dir.empty()) dirs.emplace_back(bin_dir);
  if (const char* env = std::getenv("MITORI_BIN_DIR"); env != nullptr && *env != '\0') dirs.emplace_back(env);
  dirs.push_back(self_executable().parent_path());
  if (const char* path = std::getenv("PATH")) {
    std::stringstream ss(path);
    for (std::string d; std::getline(ss, d, ':');)
      if (!d.empty()) dirs.emplace_back(d);
  }
  for (const auto& d : dirs) {
    const fs::path candidate = d / executable;
    if (access(candidate.c_str(), X_OK) == 0) return fs::absolute(candidate);
  }
  std::string searched;
  for (const auto& d : dirs) searched += "\n  " + d.string();
  throw ToolError(executable + " not found (use --bin-dir or MITORI_BIN_DIR); searched:" + searched);
}

// The launcher's environment, with what the deployment sets for the service in place of any
// value the user had.
std::vector<std::string> child_environment(const deploy::ServiceCommand& command) {
  std::vector<std::string> env;
  auto set_here = [&](const std::string& key) {
    if (std::find(std::begin(deploy::kReservedEnvironment), std::end(deploy::kReservedEnvironment), key) !=
        std::end(deploy::kReservedEnvironment))
      return true;
    return std::any_of(command.env.begin(), command.env.end(), [&](const auto& kv) { return kv.first == key; });
  };
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    if (!set_here(entry.substr(0, entry.find('=')))) env.push_back(entry);
  }
  for (const auto& [key, value] : command.env) env.push_back(key + "=" + value);
  return env;
}

SupervisedService supervised(const deploy::Deployment& d, const deploy::HostSpec& host, const deploy::ServiceSpec& s,
                             const fs::path& xml, const fs::path& log_dir, const std::string& bin_dir) {
  const deploy::ServiceCommand command = deploy::service_command(d, host, s, xml);
  SupervisedService out;
  out.name = s.name;
  out.program = s.program;
  out.command.executable = find_program(command.executable, bin_dir).string();
  out.command.argv = {out.command.executable};
  out.command.argv.insert(out.command.argv.end(), command.args.begin(), command.args.end());
  out.command.env = child_environment(command);
  out.command.cpu_affinity = s.cpu_affinity;
  out.command.realtime_priority = s.realtime_priority;
  out.restart = s.restart;
  out.stop_timeout_s = s.stop_timeout_s;
  out.log_file = log_dir / (s.name + ".log");
  return out;
}

// Problems a file cannot show: CPUs this machine lacks, real-time priority it will not grant.
void check_scheduling(const deploy::HostSpec& host, std::vector<std::string>& errors,
                      std::vector<std::string>& warnings) {
  const auto cpus = usable_cpus();
  for (const auto& s : host.services) {
    for (const int cpu : s.cpu_affinity)
      if (std::find(cpus.begin(), cpus.end(), cpu) == cpus.end())
        errors.push_back("service '" + s.name + "': cpu_affinity names CPU " + std::to_string(cpu) +
                         ", which this process cannot use (usable: " + std::to_string(cpus.size()) + " CPUs)");
    if (s.realtime_priority > 0 && !realtime_allowed(s.realtime_priority))
      warnings.push_back("service '" + s.name + "': realtime_priority " + std::to_string(s.realtime_priority) +
                         " is not permitted here (run as root, raise RLIMIT_RTPRIO, or run the host "
                         "under systemd: mitori deploy systemd); it runs with the normal scheduler");
  }
}

std::string quoted(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    const bool plain = a.find_first_of(" \t\"'$\\") == std::string::npos && !a.empty();
    out += (out.empty() ? "" : " ") + (plain ? a : "'" + a + "'");
  }
  return out;
}

int print_status(const fs::path& status_file) {
  std::ifstream in(status_file);
  if (!in) {
    std::cerr << "no status at " << status_file.string() << ": no launcher has run with this log folder\n";
    return 1;
  }
  std::string first;
  std::getline(in, first);
  long pid = 0;
  std::sscanf(first.c_str(), "# mitori launch, pid %ld", &pid);
  // EPERM: alive, only not ours to signal (a launcher run as root, asked by a user).
  const bool alive = pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
  std::cout << first << (alive ? "" : "  (NOT RUNNING: this is its last status)") << "\n" << in.rdbuf();
  return alive ? 0 : 1;
}

}  // namespace

int run_launch(const LaunchOptions& o) {
  deploy::Deployment d = load_deployment(o.file);
  if (o.domain >= 0) d.domain = o.domain;
  const deploy::HostSpec& host = select_host(d, o.host);
  const fs::path log_dir = host_log_dir(d, host, o.log_dir);
  const fs::path status_file = log_dir / "status";
  if (o.show_status) return print_status(status_file);

  NetworkCheck net = check_host_network(host, d.dds);
  check_scheduling(host, net.errors, net.warnings);
  for (const auto& w : net.warnings) std::cerr << "warning: " << w << "\n";
  if (!net.errors.empty()) {
    std::string text = "cannot launch host '" + host.name + "' here:";
    for (const auto& e : net.errors) text += "\n  " + e;
    // A dry run shows any host's plan on any machine (a laptop reviewing the arm controller's),
    // saying what would stop it here.
    if (!o.dry_run) throw ToolError(text);
    std::cerr << "note: " << text << "\n";
  }
  const fs::path xml = log_dir / ("cyclone-" + host.name + ".xml");
  if (!o.dry_run) {  // a dry run leaves nothing behind
    fs::create_directories(log_dir);
    std::ofstream out(xml, std::ios::trunc);
    out << deploy::cyclone_xml(d, host.name);
    if (!out) throw ToolError(xml.string() + ": cannot write");
  }
  std::vector<SupervisedService> services;
  for (const auto& s : host.services) services.push_back(supervised(d, host, s, xml, log_dir, o.bin_dir));

  if (o.dry_run) {
    std::cout << "host " << host.name << " of " << d.file.string() << " (domain " << d.domain << "), DDS config "
              << xml.string() << ", logs in " << log_dir.string() << " (dry run: nothing written)\n";
    for (const auto& s : services) {
      std::cout << s.name << ": " << quoted(s.command.argv) << "\n";
      if (!s.command.cpu_affinity.empty()) {
        std::cout << "  cpu_affinity:";
        for (const int c : s.command.cpu_affinity) std::cout << " " << c;
        std::cout << "\n";
      }
      if (s.command.realtime_priority > 0) std::cout << "  SCHED_FIFO priority " << s.command.realtime_priority << "\n";
      std::cout << "  restart " << deploy::to_string(s.restart.policy) << ", log " << s.log_file.string() << "\n";
    }
    return 0;
  }
  if (services.empty()) {
    std::cout << "host " << host.name << " runs no services in " << d.file.string() << "; its DDS config for tools is "
              << xml.string() << "\n";
    return 0;
  }
  // One launcher per host and folder: a second would start every service twice. The lock is
  // held (the descriptor stays open) until this process ends, however it ends.
  const int lock_fd = open((log_dir / "launch.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd < 0 || flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw ToolError("another mitori launch already runs host '" + host.name + "' with " + log_dir.string() +
                    " (see `mitori launch " + o.file + " --host " + host.name + " --log-dir " + log_dir.string() +
                    " --status`)");
  SupervisorOptions so;
  so.colour = !o.no_colour && isatty(STDOUT_FILENO) && std::getenv("NO_COLOR") == nullptr;
  so.keyboard = isatty(STDIN_FILENO);
  so.status_file = status_file;
  so.launcher_log = log_dir / "launch.log";
  Supervisor supervisor(std::move(services), so);
  std::printf(
      "launch | host %s of %s: %zu service(s) on domain %d; logs and DDS config in %s\n"
      "launch | Ctrl-C stops them; %s`kill -USR1 %d` or `mitori launch %s --host %s --log-dir %s --status` "
      "shows status\n",
      host.name.c_str(), d.file.c_str(), host.services.size(), d.domain, log_dir.c_str(), so.keyboard ? "Enter, " : "",
      getpid(), d.file.c_str(), host.name.c_str(), log_dir.c_str());
  std::fflush(stdout);
  return supervisor.run();
}

}  // namespace mitori::tools
